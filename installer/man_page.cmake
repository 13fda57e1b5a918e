# Writes the gzipped man page of PROGRAM from its own --help and --version (help2man), so that the
# page cannot drift from the program. COMMANDS (optional) are sub-commands, words joined by ':'
# ("sessions:list"): each one's --help goes into a COMMANDS section.
# cmake -DHELP2MAN=help2man -DGZIP=gzip -DPROGRAM=path -DNAME=hybridarm-cli -DWHAT="one line"
#       -DCOMMANDS="reproduce;sessions:list" -DEPOCH=seconds -DOUTPUT=hybridarm-cli.1.gz
#       -P man_page.cmake
foreach(var HELP2MAN GZIP PROGRAM NAME WHAT EPOCH OUTPUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "man_page.cmake: -D${var}=... is missing")
  endif()
endforeach()

# The program runs by its name from PATH, so that its usage lines name it as a user types it, with
# HOME=~ and no XDG_DATA_HOME, so that the default database reads ~/.local/share/..., not the
# builder's home; without a display, as on a build machine.
get_filename_component(program_dir ${PROGRAM} DIRECTORY)
get_filename_component(program_name ${PROGRAM} NAME)
if(NOT program_name STREQUAL NAME)
  message(FATAL_ERROR "man_page.cmake: PROGRAM ${PROGRAM} is not called ${NAME}")
endif()
set(run ${CMAKE_COMMAND} -E env --unset=XDG_DATA_HOME --unset=DISPLAY --unset=WAYLAND_DISPLAY
    --unset=QT_QPA_PLATFORM "HOME=~" "PATH=${program_dir}:$ENV{PATH}" LC_ALL=C.UTF-8
    SOURCE_DATE_EPOCH=${EPOCH})

get_filename_component(out_dir ${OUTPUT} DIRECTORY)
set(work ${out_dir}/${NAME}.man)
file(MAKE_DIRECTORY ${work})

# Text as roff: a backslash is \e; a line that starts with . or ' would be a request.
function(as_roff text out_var)
  string(REPLACE "\\" "\\e" text "${text}")
  string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" text "${text}")
  set(${out_var} "${text}" PARENT_SCOPE)
endfunction()

set(include_text "")
if(COMMANDS)
  # The command overview is laid out by hand (commands whose usage takes several lines), which
  # help2man's option parser would reflow: it goes in as it is printed.
  execute_process(COMMAND ${run} ${NAME} --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "'${NAME} --help' failed (exit ${rc})")
  endif()
  string(REGEX REPLACE "^Usage:[^\n]*\n\n?" "" help "${help}")
  as_roff("${help}" help)
  string(APPEND include_text "[=DESCRIPTION]\n.nf\n${help}\n.fi\n")
  string(APPEND include_text "[COMMANDS]\n")
  foreach(command IN LISTS COMMANDS)
    string(REPLACE ":" ";" words "${command}")
    string(REPLACE ":" " " title "${command}")
    execute_process(COMMAND ${run} ${NAME} ${words} --help
                    OUTPUT_VARIABLE help ERROR_VARIABLE err RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0 OR help STREQUAL "")
      message(FATAL_ERROR "'${NAME} ${title} --help' failed (exit ${rc}): ${err}")
    endif()
    as_roff("${help}" help)
    string(APPEND include_text ".SS \"${NAME} ${title}\"\n.nf\n${help}\n.fi\n")
  endforeach()
endif()

# What both pages share: the files the programs read and write, and each other.
string(APPEND include_text "[FILES]\n"
  ".TP\n/usr/share/hybridarm/profiles/paper-j2.json\n"
  "The default device profile, as a file to copy and adapt; the programs have it built in, "
  "--profile FILE loads another.\n"
  ".TP\n/usr/share/hybridarm/can/hybridarm.dbc\n"
  "Every CAN frame of the default profile in Vector DBC, for CAN tools.\n"
  ".TP\n~/.local/share/HybridArm/hybridarm/hybridarm.sqlite\n"
  "The session database when --db is not given ($XDG_DATA_HOME/HybridArm/hybridarm/ when "
  "XDG_DATA_HOME is set).\n"
  ".TP\n/usr/share/doc/hybridarm/\n"
  "The user documentation, and examples for the real device's set-up.\n")
if(NAME STREQUAL "hybridarm")
  string(APPEND include_text "[SEE ALSO]\n.BR hybridarm-cli (1)\n")
else()
  string(APPEND include_text "[SEE ALSO]\n.BR hybridarm (1)\n")
endif()
file(WRITE ${work}/include.h2m "${include_text}")

execute_process(
  COMMAND ${run} ${HELP2MAN} --no-info --section=1 --name=${WHAT} --include=${work}/include.h2m
          --output=${work}/${NAME}.1 ${NAME}
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "help2man ${NAME} failed (exit ${rc}): ${err}")
endif()
execute_process(COMMAND ${GZIP} -9n -c ${work}/${NAME}.1 OUTPUT_FILE ${OUTPUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(REMOVE ${OUTPUT})
  message(FATAL_ERROR "gzip ${NAME}.1 failed (exit ${rc})")
endif()
