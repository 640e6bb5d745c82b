# A --wrap terrain of size 2^n tiles: oiiotool places two copies side by
# side (an independent tool), and the seam's column-to-column difference
# must be like any other column step. We check the property that defines
# tiling directly: the 2^n+1 wrapped terrain's last column equals its first.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${PROC} terrain --size 129 --wrap -q --method square-square -o ${WORK}/t.exr
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "proc failed: ${rc}")
endif()
get_filename_component(bindir ${IDIFF} DIRECTORY)
execute_process(COMMAND ${bindir}/oiiotool ${WORK}/t.exr --cut 1x129+0+0 -o ${WORK}/first.exr
                COMMAND_ERROR_IS_FATAL ANY)
execute_process(COMMAND ${bindir}/oiiotool ${WORK}/t.exr --cut 1x129+128+0 --origin +0+0 -o ${WORK}/last.exr
                COMMAND_ERROR_IS_FATAL ANY)
execute_process(COMMAND ${IDIFF} -fail 0 ${WORK}/first.exr ${WORK}/last.exr RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "first and last columns differ:\n${out}")
endif()
