# Command-line tests: each runs `matrixtree <subcommand>` through mtCheckCommand.cmake, which
# checks the exit code, the output and the files written.
set(matrixtree_check "${CMAKE_CURRENT_SOURCE_DIR}/mtCheckCommand.cmake")
set(matrixtree_cli_out "${MATRIXTREE_TEST_OUTPUT_DIR}/cli")
file(MAKE_DIRECTORY "${matrixtree_cli_out}")

#[==[
matrixtree_add_cli_test(<name> COMMAND <arg>... [EXIT <code>] [OUTPUT <regex>...]
                        [FORBID <regex>...] [FILES <path>...] [CONTAINS <path|regex>...]
                        [CLEAN <dir>] [MKDIR <dir>] [XVFB] [TIMEOUT <s>])
#]==]
function (matrixtree_add_cli_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "XVFB" "EXIT;CLEAN;MKDIR;TIMEOUT" "COMMAND;OUTPUT;FORBID;FILES;CONTAINS")
  if (NOT DEFINED arg_EXIT)
    set(arg_EXIT 0)
  endif ()
  if (NOT arg_TIMEOUT)
    set(arg_TIMEOUT 600)
  endif ()
  set(command $<TARGET_FILE:matrixtree> ${arg_COMMAND})
  if (arg_XVFB)
    set(command ${MATRIXTREE_XVFB_RUN} ${command})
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
      "-DMKDIR=${arg_MKDIR}"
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
# The report is the program matrixtree-bench; `matrixtree bench` runs it (both are tested).
if (TARGET matrixtree-bench)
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
  add_test(NAME CLI.BenchProgramBadArguments
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:matrixtree-bench>|;--points|;zero"
      -DEXPECT_EXIT=2 "-DEXPECT_OUTPUT=matrixtree-bench: --points needs a positive integer"
      -P "${matrixtree_check}")
  add_test(NAME CLI.BenchProgramHelp
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:matrixtree-bench>|;--help"
      "-DEXPECT_OUTPUT=usage: matrixtree-bench" -P "${matrixtree_check}")
  set_tests_properties(CLI.BenchProgramBadArguments CLI.BenchProgramHelp PROPERTIES LABELS cli)
endif ()
# A matrixtree with no matrixtree-bench beside it (an installation): a clear error.
set(lone "${matrixtree_cli_out}/lone")
add_test(NAME CLI.BenchWithoutTheBenchProgram
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=sh|;-c|;mkdir -p \"$1\" && cp \"$0\" \"$1/matrixtree\" && exec \"$1/matrixtree\" bench --quick|;$<TARGET_FILE:matrixtree>|;${lone}"
    -DEXPECT_EXIT=1 "-DEXPECT_OUTPUT=matrixtree-bench, which is not beside this matrixtree"
    "-DFORBID_OUTPUT=report written" "-DCLEAN=${lone}" -P "${matrixtree_check}")
set_tests_properties(CLI.BenchWithoutTheBenchProgram PROPERTIES LABELS cli)

#------------------------------------------------------------------------------
# The Python examples (Examples/Python), pvpython style, run with the Python VTK wraps for on a
# mesh the CLI writes first.
set(eout "${matrixtree_cli_out}/examples")
matrixtree_add_cli_test(ExamplesMesh
  COMMAND scene --cells 20000 --out "${eout}/channel.vtu"
  CLEAN "${eout}" MKDIR "${eout}" FILES "${eout}/channel.vtu" OUTPUT "wrote")
set_tests_properties(CLI.ExamplesMesh PROPERTIES FIXTURES_SETUP examples_mesh)

if (MATRIXTREE_WRAP_PYTHON)
  set(examples "${CMAKE_SOURCE_DIR}/Examples/Python")
  set(python_env "PYTHONPATH=${CMAKE_BINARY_DIR}/${MATRIXTREE_PYTHON_DESTINATION}")

  #[==[ matrixtree_add_example(<name> SCRIPT <file> ARGS <arg>... [XVFB] [OUTPUT <regex>...]
                                [FILES <path>...] [CONTAINS <path|regex>...]) #]==]
  function (matrixtree_add_example name)
    cmake_parse_arguments(PARSE_ARGV 1 arg "XVFB" "SCRIPT" "ARGS;OUTPUT;FILES;CONTAINS")
    set(command "${Python3_EXECUTABLE}" "${examples}/${arg_SCRIPT}" ${arg_ARGS})
    set(props)
    if (arg_XVFB)
      set(command ${MATRIXTREE_XVFB_RUN} ${command})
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
    OUTPUT "50000 points: [0-9]+ inside" "vtkCellTreeLocator agrees on [0-9]+ of [0-9]+ points")
  matrixtree_add_example(RenderToPng SCRIPT render_png.py XVFB
    ARGS "${eout}/channel.vtu" "${eout}/picture.png" pressure
    FILES "${eout}/picture-surface.png" "${eout}/picture-volume.png")
endif ()

#------------------------------------------------------------------------------
# The subcommands on the mesh the scene subcommand wrote (fixture), and their errors.
set(mesh "${eout}/channel.vtu")
set(inputs "${CMAKE_CURRENT_BINARY_DIR}/inputs")
file(MAKE_DIRECTORY "${inputs}")
# Three points: inside the channel, inside, and far outside.
file(WRITE "${inputs}/points.csv" "x,y,z\n1.0,4.0,2.0\n12.5,2.0,1.0\n-50,0,0\n")
file(WRITE "${inputs}/bad.csv" "x,y,z\n1.0,4.0\nnot,a,number\n")
file(WRITE "${inputs}/garbage.vtu" "this is not a VTK file\n")
# A legacy-VTK triangle: a surface, not tetrahedra.
file(WRITE "${inputs}/triangle.vtk" "# vtk DataFile Version 3.0\ntriangle\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\nPOLYGONS 1 4\n3 0 1 2\n")

function (matrixtree_add_mesh_test name)
  matrixtree_add_cli_test(${name} ${ARGN})
  set_tests_properties(CLI.${name} PROPERTIES FIXTURES_REQUIRED examples_mesh)
endfunction ()

matrixtree_add_mesh_test(LocateToCsv
  COMMAND locate "${mesh}" "${inputs}/points.csv"
  OUTPUT "id,x,y,z,.*pressure.*vtkValidPointMask.*vtkCellId" "\n2,-50,0,0,[^\n]*,0,-1\n"
    "located 3 points \\(2 inside\\)")
matrixtree_add_mesh_test(LocateToVtp
  COMMAND locate "${mesh}" "${inputs}/points.csv" --out "${matrixtree_cli_out}/located.vtp" --backend host
  FILES "${matrixtree_cli_out}/located.vtp" OUTPUT "wrote")
matrixtree_add_mesh_test(LocateNeedsTwoFiles
  COMMAND locate "${mesh}" EXIT 2 OUTPUT "locate needs a mesh and a points file")
matrixtree_add_mesh_test(LocateMissingMesh
  COMMAND locate "${inputs}/missing.vtu" "${inputs}/points.csv" EXIT 1 OUTPUT "no such file")
matrixtree_add_mesh_test(LocateUnreadableMesh
  COMMAND locate "${inputs}/garbage.vtu" "${inputs}/points.csv" EXIT 1 OUTPUT "cannot read .*garbage.vtu")
matrixtree_add_mesh_test(LocateUnknownExtension
  COMMAND locate "${inputs}/points.csv" "${inputs}/points.csv" EXIT 1 OUTPUT "unknown extension '.csv'")
matrixtree_add_mesh_test(LocateSurfaceIsNotTetrahedra
  COMMAND locate "${inputs}/triangle.vtk" "${inputs}/points.csv" EXIT 1
  OUTPUT "not an unstructured grid of tetrahedra")
matrixtree_add_mesh_test(LocateBadPointsFile
  COMMAND locate "${mesh}" "${inputs}/bad.csv" EXIT 1 OUTPUT "bad.csv:2: expected x,y,z numbers")
matrixtree_add_mesh_test(LocateBadPrecision
  COMMAND locate "${mesh}" "${inputs}/points.csv" --precision double EXIT 2
  OUTPUT "--precision needs float32, float64 or adaptive")
matrixtree_add_mesh_test(LocateBadOutputExtension
  COMMAND locate "${mesh}" "${inputs}/points.csv" --out "${matrixtree_cli_out}/x.vtu" EXIT 2
  OUTPUT "write it as .vtp")

matrixtree_add_mesh_test(ProbeLine
  COMMAND probe "${mesh}" --line 0.5,4,2,19.5,4,2 --samples 50
  OUTPUT "id,x,y,z,.*velocity_0" "\n49,19.5,4,2,")
matrixtree_add_mesh_test(ProbePlane
  COMMAND probe "${mesh}" --plane 10,4,2,0,0,1 --resolution 20 --size 6 --out "${matrixtree_cli_out}/plane.vtp"
  FILES "${matrixtree_cli_out}/plane.vtp" OUTPUT "441 points")
matrixtree_add_mesh_test(ProbePoints
  COMMAND probe "${mesh}" --points "${inputs}/points.csv" OUTPUT "\n1,12.5,2,1,")
matrixtree_add_mesh_test(ProbeBadLine
  COMMAND probe "${mesh}" --line 1,2,3 EXIT 2 OUTPUT "--line needs 6 comma-separated numbers")
matrixtree_add_mesh_test(ProbeNeedsOneShape
  COMMAND probe "${mesh}" EXIT 2 OUTPUT "exactly one of --line, --plane or --points")
matrixtree_add_mesh_test(ProbeBadSamples
  COMMAND probe "${mesh}" --line 0,0,0,1,1,1 --samples 1 EXIT 2 OUTPUT "--samples needs an integer")

matrixtree_add_mesh_test(RenderMesh XVFB
  COMMAND render "${mesh}" --out "${matrixtree_cli_out}/render.png" --size 240x160 --array pressure
  FILES "${matrixtree_cli_out}/render-surface.png" "${matrixtree_cli_out}/render-volume.png"
  OUTPUT "surface ray cast" "volume ray cast")
matrixtree_add_mesh_test(RenderSurfaceOfASurface XVFB
  COMMAND render "${inputs}/triangle.vtk" --out "${matrixtree_cli_out}/triangle.png" --size 64x64
  FILES "${matrixtree_cli_out}/triangle.png")
matrixtree_add_mesh_test(RenderVolumeNeedsTetrahedra XVFB
  COMMAND render "${inputs}/triangle.vtk" --mode volume EXIT 2 OUTPUT "needs an unstructured grid")
matrixtree_add_mesh_test(RenderBadOutput
  COMMAND render "${mesh}" --out picture.jpg EXIT 2 OUTPUT "--out needs a .png file")
# The PNG writer's checks: a file that cannot be written is an error, and none is left behind.
matrixtree_add_mesh_test(RenderWhereNoFileCanBe XVFB
  COMMAND render "${mesh}" --mode surface --size 64x64 --out /proc/matrixtree-test.png EXIT 1
  OUTPUT "cannot write /proc/matrixtree-test.png" FORBID "wrote")
matrixtree_add_mesh_test(RenderIntoNoDirectory XVFB
  COMMAND render "${mesh}" --mode surface --size 64x64
    --out "${matrixtree_cli_out}/no-such-dir/picture.png" EXIT 1
  OUTPUT "cannot write .*picture.png: no directory" FORBID "wrote")
matrixtree_add_mesh_test(RenderBadArray XVFB
  COMMAND render "${mesh}" --array nope --out "${matrixtree_cli_out}/nope.png" EXIT 2
  OUTPUT "no point array 'nope'")
# Without an X display: a clear error, not a crash.
add_test(NAME CLI.RenderWithoutDisplay
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${CMAKE_COMMAND}|;-E|;env|;--unset=DISPLAY|;$<TARGET_FILE:matrixtree>|;render|;${mesh}"
    -DEXPECT_EXIT=1 "-DEXPECT_OUTPUT=needs an X display" -P "${matrixtree_check}")
set_tests_properties(CLI.RenderWithoutDisplay PROPERTIES LABELS cli FIXTURES_REQUIRED examples_mesh)

# The main job, small: probed data, pictures and the table against vtkProbeFilter.
matrixtree_add_cli_test(MainJobSmall XVFB
  COMMAND demo --cells 5000 --points 20000 --out "${matrixtree_cli_out}/job" --tree-layer
  CLEAN "${matrixtree_cli_out}/job"
  OUTPUT "vtkMatrixTreeProbeFilter" "vtkProbeFilter \\+ vtkCellTreeLocator" "max \\|dv\\|"
    "the tree's leaves in the plane"
  FILES "${matrixtree_cli_out}/job/channel-probed.vtp" "${matrixtree_cli_out}/job/channel-surface.png"
    "${matrixtree_cli_out}/job/channel-volume.png" "${matrixtree_cli_out}/job/channel-flow.png")
matrixtree_add_cli_test(MainJobBadArgument
  COMMAND demo --cells lots EXIT 2 OUTPUT "--cells needs an integer")
matrixtree_add_cli_test(SceneBadOutput
  COMMAND scene --cells 500 --out "${matrixtree_cli_out}/no-such-dir/x.vtu" EXIT 1 OUTPUT "no directory")
# The hybrid channel written and probed back: its prisms and pyramids are located like any cell.
matrixtree_add_cli_test(SceneHybrid
  COMMAND scene --cells 3000 --hybrid --out "${matrixtree_cli_out}/hybrid-channel.vtu"
  OUTPUT "hybrid boundary layer" "vtkWedge" "vtkPyramid" "vtkTetra"
  FILES "${matrixtree_cli_out}/hybrid-channel.vtu")
matrixtree_add_cli_test(ProbeHybrid
  COMMAND probe "${matrixtree_cli_out}/hybrid-channel.vtu" --line 4.3,4,2,5.7,4,2 --samples 200
  # valid in the boundary layer (x = 4.4: r = 0.6), invalid inside the cylinder (x = 5)
  OUTPUT "\n[0-9]+,4\\.4[0-9]*,4,2,[-+0-9.e]+,[-+0-9.e]+,[-+0-9.e]+,[-+0-9.e]+,1"
    "\n[0-9]+,5(\\.0[0-9]*)?,4,2,0,0,0,[-+0-9.e]+,0")
set_tests_properties(CLI.SceneHybrid PROPERTIES FIXTURES_SETUP hybrid_channel)
set_tests_properties(CLI.ProbeHybrid PROPERTIES FIXTURES_REQUIRED hybrid_channel)
matrixtree_add_cli_test(UnknownCommand COMMAND frobnicate EXIT 2 OUTPUT "unknown command 'frobnicate'")
matrixtree_add_cli_test(Help COMMAND help OUTPUT "usage: matrixtree" "locate MESH POINTS")

#------------------------------------------------------------------------------
# Bad input files and failed writes: a clear message and a failing exit code, never a crash or
# "wrote" (issue 11). vtkPLYReader and vtkSTLReader crash or read nothing on these.
set(bad "${inputs}/bad")
file(MAKE_DIRECTORY "${bad}")
set(ply_header "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n")
file(WRITE "${bad}/truncated.ply" "${ply_header}0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0\n")
file(WRITE "${bad}/index-out-of-range.ply" "${ply_header}0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 99\n")
file(WRITE "${bad}/no-end-header.ply" "ply\nformat ascii 1.0\nelement vertex 4\n")
# A binary STL whose header announces 0x41414141 triangles, then a few bytes.
string(REPEAT "x" 80 stl_header)
file(WRITE "${bad}/truncated.stl" "${stl_header}AAAAjunk")
set(tets_header "# vtk DataFile Version 3.0\nbad\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\n")
file(WRITE "${bad}/id-out-of-range.vtk" "${tets_header}CELLS 2 10\n4 0 1 2 3\n4 0 1 2 77\nCELL_TYPES 2\n10\n10\n")
file(WRITE "${bad}/short-tetrahedron.vtk" "${tets_header}CELLS 2 8\n4 0 1 2 3\n2 0 1\nCELL_TYPES 2\n10\n10\n")
file(WRITE "${bad}/surface-id-out-of-range.vtk" "# vtk DataFile Version 3.0\nbad\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\nPOLYGONS 2 8\n3 0 1 2\n3 0 1 9\n")
file(WRITE "${bad}/two-point-polygon.vtk" "# vtk DataFile Version 3.0\nbad\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\nPOLYGONS 2 7\n3 0 1 2\n2 0 1\n")
file(WRITE "${bad}/index-out-of-range.obj" "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 99\n")
file(CREATE_LINK /dev/full "${bad}/full.csv" SYMBOLIC)
file(WRITE "${bad}/bad-first-row.csv" "1.0,abc,2.0\n1.0,4.0,2.0\n")

matrixtree_add_cli_test(BadPlyTruncated
  COMMAND locate "${bad}/truncated.ply" "${inputs}/points.csv" EXIT 1
  OUTPUT "cannot read .*truncated.ply: face 1 is cut short")
matrixtree_add_cli_test(BadPlyIndexOutOfRange XVFB
  COMMAND render "${bad}/index-out-of-range.ply" --out "${matrixtree_cli_out}/bad.png" EXIT 1
  OUTPUT "face 1 names vertex 99, but there are 4 vertices" FORBID "wrote")
matrixtree_add_cli_test(BadPlyHeader
  COMMAND locate "${bad}/no-end-header.ply" "${inputs}/points.csv" EXIT 1 OUTPUT "no end_header")
matrixtree_add_cli_test(BadStlTruncated XVFB
  COMMAND render "${bad}/truncated.stl" --out "${matrixtree_cli_out}/bad.png" EXIT 1
  OUTPUT "truncated: its header announces 1094795585 triangles" FORBID "wrote")
matrixtree_add_cli_test(BadTetrahedronIdOutOfRange
  COMMAND locate "${bad}/id-out-of-range.vtk" "${inputs}/points.csv" EXIT 1
  OUTPUT "Cell 1 \\(a vtkTetra\\) names point 77, but the data set has 4 points")
matrixtree_add_cli_test(BadTetrahedronIdOutOfRangeRender XVFB
  COMMAND render "${bad}/id-out-of-range.vtk" --out "${matrixtree_cli_out}/bad.png" EXIT 1
  OUTPUT "names point 77" FORBID "wrote")
matrixtree_add_cli_test(BadTetrahedronWithTwoIds
  COMMAND probe "${bad}/short-tetrahedron.vtk" --line 0,0,0,1,1,1 EXIT 1
  OUTPUT "has 2 point ids, but a vtkTetra has 4")
matrixtree_add_cli_test(BadSurfaceIdOutOfRange XVFB
  COMMAND render "${bad}/surface-id-out-of-range.vtk" --out "${matrixtree_cli_out}/bad.png" EXIT 1
  OUTPUT "names point 9" FORBID "wrote")
matrixtree_add_cli_test(BadTwoPointPolygon XVFB
  COMMAND render "${bad}/two-point-polygon.vtk" --out "${matrixtree_cli_out}/bad.png" EXIT 1
  OUTPUT "has 2 point ids, but one needs at least 3" FORBID "wrote")
matrixtree_add_cli_test(BadObjIndexOutOfRange
  COMMAND locate "${bad}/index-out-of-range.obj" "${inputs}/points.csv" EXIT 1 OUTPUT "names point 98")
matrixtree_add_mesh_test(BadFirstRowOfPoints
  COMMAND locate "${mesh}" "${bad}/bad-first-row.csv" EXIT 1
  OUTPUT "bad-first-row.csv:1: expected x,y,z numbers")
# The inputs fuzzing found crashing VTK's readers (Testing/Fuzz/regressions): a clear error.
file(GLOB fuzz_regressions "${CMAKE_SOURCE_DIR}/Testing/Fuzz/regressions/readers/*")
foreach (input IN LISTS fuzz_regressions)
  get_filename_component(input_name "${input}" NAME)
  matrixtree_add_cli_test(FuzzRegression.${input_name}
    COMMAND locate "${input}" "${inputs}/points.csv" EXIT 1
    OUTPUT "matrixtree locate: [^\n]*${input_name}"
    FORBID "located")
endforeach ()
# VTK 9.1's OBJ and legacy readers crash on these two (a face with texture and normal indices
# where the file has neither; a control character in the connectivity): they run in a child
# process, so the crash is the message.
set(fuzz_inputs "${CMAKE_SOURCE_DIR}/Testing/Fuzz/regressions/readers")
matrixtree_add_cli_test(CrashingObjReader
  COMMAND locate "${fuzz_inputs}/fuzz-15.obj" "${inputs}/points.csv" EXIT 1
  OUTPUT "cannot read .*fuzz-15.obj: VTK's vtkOBJReader failed on it, it crashed \\(Segmentation fault\\); the file is malformed")
matrixtree_add_cli_test(CrashingLegacyReader
  COMMAND locate "${fuzz_inputs}/fuzz-16.vtk" "${inputs}/points.csv" EXIT 1
  OUTPUT "cannot read .*fuzz-16.vtk: VTK's vtkDataSetReader failed on it, it crashed")
matrixtree_add_mesh_test(WriteToAFullDevice
  COMMAND locate "${mesh}" "${inputs}/points.csv" --out "${bad}/full.csv" EXIT 1
  OUTPUT "cannot write .*full.csv: No space left on device" FORBID "wrote")
matrixtree_add_mesh_test(WriteWhereNoFileCanBe
  COMMAND locate "${mesh}" "${inputs}/points.csv" --out /proc/matrixtree-test.vtp EXIT 1
  OUTPUT "cannot write /proc/matrixtree-test.vtp" FORBID "wrote")
matrixtree_add_mesh_test(WriteLegacyWhereNoFileCanBe
  COMMAND locate "${mesh}" "${inputs}/points.csv" --out /proc/matrixtree-test.vtk EXIT 1
  OUTPUT "cannot write /proc/matrixtree-test.vtk: Unable to open file" FORBID "wrote")
matrixtree_add_mesh_test(OpenCLBackendWithoutADevice
  COMMAND locate "${mesh}" "${inputs}/points.csv" --backend opencl EXIT 1
  OUTPUT "probing failed" FORBID "located")
file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/no-icd-vendors")
set_tests_properties(CLI.OpenCLBackendWithoutADevice PROPERTIES
  ENVIRONMENT "OCL_ICD_VENDORS=${CMAKE_CURRENT_BINARY_DIR}/no-icd-vendors")

if (TARGET matrixtree-bench)
  matrixtree_add_cli_test(BenchUnreadableFile
    COMMAND bench "${inputs}/garbage.vtu" EXIT 1 OUTPUT "cannot read .*garbage.vtu")
endif ()
