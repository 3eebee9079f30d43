# Command-line tests: each runs `matrixtree <subcommand>` through mtCheckCommand.cmake, which
# checks the exit code, the output and the files written.
set(matrixtree_check "${CMAKE_CURRENT_SOURCE_DIR}/mtCheckCommand.cmake")
set(matrixtree_cli_out "${MATRIXTREE_TEST_OUTPUT_DIR}/cli")
file(MAKE_DIRECTORY "${matrixtree_cli_out}")

#[==[
matrixtree_add_cli_test(<name> COMMAND <arg>... [EXIT <code>] [OUTPUT <regex>...]
                        [FORBID <regex>...] [FILES <path>...] [CONTAINS <path|regex>...]
                        [CLEAN <dir>] [XVFB] [TIMEOUT <s>])
#]==]
function (matrixtree_add_cli_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "XVFB" "EXIT;CLEAN;TIMEOUT" "COMMAND;OUTPUT;FORBID;FILES;CONTAINS")
  if (NOT DEFINED arg_EXIT)
    set(arg_EXIT 0)
  endif ()
  if (NOT arg_TIMEOUT)
    set(arg_TIMEOUT 600)
  endif ()
  set(command $<TARGET_FILE:matrixtree> ${arg_COMMAND})
  if (arg_XVFB)
    set(command xvfb-run -a -s "-screen 0 1280x1024x24" ${command})
  endif ()
  # Lists travel to the script with | for ; (cmake -D splits nothing, the script turns them back).
  string(REPLACE ";" "|;" command_arg "${command}")
  add_test(NAME CLI.${name}
    COMMAND ${CMAKE_COMMAND}
      "-DCOMMAND=${command_arg}"
      "-DEXPECT_EXIT=${arg_EXIT}"
      "-DEXPECT_OUTPUT=${arg_OUTPUT}"
      "-DFORBID_OUTPUT=${arg_FORBID}"
      "-DEXPECT_FILES=${arg_FILES}"
      "-DFILE_CONTAINS=${arg_CONTAINS}"
      "-DCLEAN=${arg_CLEAN}"
      -P "${matrixtree_check}")
  set(labels cli)
  set(props TIMEOUT ${arg_TIMEOUT})
  if (arg_XVFB)
    list(APPEND props RESOURCE_LOCK xvfb)
  endif ()
  set_tests_properties(CLI.${name} PROPERTIES LABELS "${labels}" ${props})
endfunction ()

#------------------------------------------------------------------------------
# bench: the whole report on tiny scenes (a smoke test of every section; figures are not checked).
if (TARGET mtBenchmark)
  set(out "${matrixtree_cli_out}/bench-quick")
  matrixtree_add_cli_test(BenchQuickReport XVFB TIMEOUT 900
    COMMAND bench --quick --out "${out}"
    CLEAN "${out}"
    OUTPUT "report written to"
    FILES "${out}/benchmarks.md" "${out}/benchmarks.csv" "${out}/plots/points-random.png"
      "${out}/plots/rays-primary.png"
    CONTAINS "${out}/benchmarks.md|## Hard cases"
      "${out}/benchmarks.md|ADAPTIVE precision over every hard case above \\(host and OpenCL\\): 0\\."
      "${out}/benchmarks.md|## Memory roofline"
      "${out}/benchmarks.csv|scene,cells,workload,method")
  matrixtree_add_cli_test(BenchBadArguments
    COMMAND bench --points zero
    EXIT 2 OUTPUT "--points needs a positive integer")
  matrixtree_add_cli_test(BenchMissingFile
    COMMAND bench "${matrixtree_cli_out}/no-such-mesh.vtu"
    EXIT 2 OUTPUT "no such file")
endif ()

#------------------------------------------------------------------------------
# The Python examples (Examples/Python), pvpython style, run with the Python VTK wraps for on a
# mesh the CLI writes first.
if (MATRIXTREE_WRAP_PYTHON)
  set(examples "${CMAKE_SOURCE_DIR}/Examples/Python")
  set(eout "${matrixtree_cli_out}/examples")
  matrixtree_add_cli_test(ExamplesMesh
    COMMAND scene --cells 20000 --out "${eout}/channel.vtu"
    CLEAN "${eout}" FILES "${eout}/channel.vtu" OUTPUT "wrote")
  set_tests_properties(CLI.ExamplesMesh PROPERTIES FIXTURES_SETUP examples_mesh)
  set(python_env "PYTHONPATH=${CMAKE_BINARY_DIR}/${MATRIXTREE_PYTHON_DESTINATION}")

  #[==[ matrixtree_add_example(<name> SCRIPT <file> ARGS <arg>... [XVFB] [OUTPUT <regex>...]
                                [FILES <path>...] [CONTAINS <path|regex>...]) #]==]
  function (matrixtree_add_example name)
    cmake_parse_arguments(PARSE_ARGV 1 arg "XVFB" "SCRIPT" "ARGS;OUTPUT;FILES;CONTAINS")
    set(command "${Python3_EXECUTABLE}" "${examples}/${arg_SCRIPT}" ${arg_ARGS})
    set(props)
    if (arg_XVFB)
      set(command xvfb-run -a -s "-screen 0 1280x1024x24" ${command})
      set(props RESOURCE_LOCK xvfb)
    endif ()
    string(REPLACE ";" "|;" command_arg "${command}")
    add_test(NAME Examples.${name}
      COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${command_arg}" "-DEXPECT_OUTPUT=${arg_OUTPUT}"
        "-DEXPECT_FILES=${arg_FILES}" "-DFILE_CONTAINS=${arg_CONTAINS}" -P "${matrixtree_check}")
    set_tests_properties(Examples.${name} PROPERTIES ENVIRONMENT "${python_env}"
      FIXTURES_REQUIRED examples_mesh LABELS python TIMEOUT 600 ${props})
  endfunction ()

  matrixtree_add_example(ProbeLineToCsv SCRIPT probe_line.py
    ARGS "${eout}/channel.vtu" "${eout}/line.csv"
    OUTPUT "200 samples, [0-9]+ inside the mesh"
    FILES "${eout}/line.csv"
    CONTAINS "${eout}/line.csv|x,y,z,.*pressure.*,valid")
  matrixtree_add_example(LocateNumpyPoints SCRIPT locate_numpy.py
    ARGS "${eout}/channel.vtu" 50000
    OUTPUT "50000 points: [0-9]+ inside" "vtkCellTreeLocator agrees on ([0-9]+) of \\1 points")
  matrixtree_add_example(RenderToPng SCRIPT render_png.py XVFB
    ARGS "${eout}/channel.vtu" "${eout}/picture.png" pressure
    FILES "${eout}/picture-surface.png" "${eout}/picture-volume.png")
endif ()
