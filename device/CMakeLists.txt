# hybridarm_device: implementations of core's Plant interface. Depends on core only, never on Qt.
