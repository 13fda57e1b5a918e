# hybridarm_warnings: one INTERFACE target linked PRIVATE by every target of ours, carrying the
# warning set and, when asked for, the sanitizers.
add_library(hybridarm_warnings INTERFACE)
target_compile_options(hybridarm_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast)
if(HYBRIDARM_WERROR)
  target_compile_options(hybridarm_warnings INTERFACE -Werror)
endif()
if(HYBRIDARM_SANITIZE AND HYBRIDARM_TSAN)
  message(FATAL_ERROR "HYBRIDARM_SANITIZE (ASan + UBSan) and HYBRIDARM_TSAN cannot be combined")
endif()
if(HYBRIDARM_TSAN)
  target_compile_options(hybridarm_warnings INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(hybridarm_warnings INTERFACE -fsanitize=thread)
endif()
if(HYBRIDARM_SANITIZE)
  target_compile_options(hybridarm_warnings INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(hybridarm_warnings INTERFACE -fsanitize=address,undefined)
endif()
