# A flat terrain's normal map is (0, 0, 1) everywhere, encoded (n+1)/2 =
# (0.5, 0.5, 1.0). The reference is made by oiiotool, independently of proc.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${PROC} terrain --size 65 --amplitude 0 --bits 8 -q --normal ${WORK}/normal.png
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "proc failed: ${rc}")
endif()
get_filename_component(bindir ${IDIFF} DIRECTORY)
execute_process(COMMAND ${bindir}/oiiotool --pattern constant:color=0.5,0.5,1.0 65x65 3 -d uint8
                        -o ${WORK}/reference.png RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "oiiotool failed: ${rc}")
endif()
execute_process(COMMAND ${IDIFF} -fail 0.004 ${WORK}/normal.png ${WORK}/reference.png
                RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "normal map differs from the reference:\n${out}")
endif()
