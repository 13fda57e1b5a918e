# Gzips INPUT into OUTPUT as Debian wants documentation compressed: -9, no name or time stamp.
# cmake -DGZIP=gzip -DINPUT=FILE -DOUTPUT=FILE.gz -P gzip.cmake
execute_process(COMMAND ${GZIP} -9n -c ${INPUT} OUTPUT_FILE ${OUTPUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(REMOVE ${OUTPUT})
  message(FATAL_ERROR "gzip ${INPUT} failed (${rc})")
endif()
