#!/bin/sh
# A qemu whose KVM hangs, as on a virtual machine with a /dev/kvm but no vmx/svm (issue #14):
# with -enable-kvm it prints what such a guest prints and never finishes; otherwise it is the
# real qemu-system-x86_64.
for arg in "$@"; do
  if [ "$arg" = "-enable-kvm" ]; then
    echo "Booting from ROM.."
    exec sleep 3600
  fi
done
exec qemu-system-x86_64 "$@"
