# `vpsim sweep` from the command line (cmake -P; tests/CMakeLists.txt sets
# VPSIM, MPIEXEC, SPEC and WORK): the table from 2 MPI ranks is the same
# bytes as from one process, and a sweep interrupted by the --stop-after test
# hook (as a kill between two points would) resumes, under MPI and without,
# reusing its finished points and writing the same bytes.
foreach(var VPSIM MPIEXEC SPEC WORK)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "mpi_sweep_test.cmake needs -D${var}=...")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK})

# Runs a command; fails the test unless its exit code is `expect`
# ("nonzero": any but 0). Its stdout goes to ${out_var}.
function(run expect out_var)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if((expect STREQUAL "nonzero" AND rc EQUAL 0) OR
     (NOT expect STREQUAL "nonzero" AND NOT rc EQUAL expect))
    message(FATAL_ERROR "exit code ${rc}, expected ${expect}: ${ARGN}\n${out}\n${err}")
  endif()
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()

function(expect_same a b)
  foreach(file results.csv results.json)
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${a}/${file} ${b}/${file}
                    RESULT_VARIABLE differ)
    if(differ)
      message(FATAL_ERROR "${a}/${file} and ${b}/${file} differ")
    endif()
  endforeach()
endfunction()

function(expect_output out pattern)
  if(NOT out MATCHES "${pattern}")
    message(FATAL_ERROR "expected '${pattern}' in:\n${out}")
  endif()
endfunction()

set(mpirun ${MPIEXEC} -n 2 --oversubscribe)
set(sweep sweep ${SPEC} --quiet)

run(0 out ${VPSIM} ${sweep} --out ${WORK}/single)
expect_output("${out}" " 0 reused")
string(REGEX MATCH "([0-9]+) points: ([0-9]+) run" counts "${out}")
set(points ${CMAKE_MATCH_1})

run(0 out ${mpirun} ${VPSIM} ${sweep} --out ${WORK}/mpi)
expect_output("${out}" "${points} points: ${points} run, 0 reused")
expect_same(${WORK}/single ${WORK}/mpi)

# Interrupted under MPI: each rank stops after 3 of its points (mpirun
# passes on the ranks' exit code 3), then resumes on 2 ranks.
run(nonzero out ${mpirun} ${VPSIM} ${sweep} --out ${WORK}/mpi_resume --stop-after 3)
if(EXISTS ${WORK}/mpi_resume/results.csv)
  message(FATAL_ERROR "a stopped sweep wrote its table")
endif()
file(GLOB journalled ${WORK}/mpi_resume/points/*.point)
list(LENGTH journalled n)
if(NOT n EQUAL 6)
  message(FATAL_ERROR "${n} points journalled after --stop-after 3 on 2 ranks, expected 6")
endif()
run(0 out ${mpirun} ${VPSIM} ${sweep} --out ${WORK}/mpi_resume)
expect_output("${out}" "6 reused")
expect_same(${WORK}/single ${WORK}/mpi_resume)

# Interrupted in one process, resumed in one process.
run(3 out ${VPSIM} ${sweep} --out ${WORK}/resume --stop-after 5)
run(0 out ${VPSIM} ${sweep} --out ${WORK}/resume)
expect_output("${out}" "5 reused")
expect_same(${WORK}/single ${WORK}/resume)
file(REMOVE_RECURSE ${WORK})
