#[==[
matrixtree_embed_sources(<sources-var> <headers-var> <file>...)

Embeds each text file (OpenCL kernels, shared host/device headers) into the binary as the C
string `<basename>Source` through VTK's vtk_encode_string, so no kernel file has to be found at
run time. Appends the generated sources and headers to the two variables.
#]==]
include("${VTK_DIR}/vtkEncodeString.cmake")
function (matrixtree_embed_sources sources_var headers_var)
  set(sources "${${sources_var}}")
  set(headers "${${headers_var}}")
  foreach (file IN LISTS ARGN)
    get_filename_component(base "${file}" NAME_WE)
    vtk_encode_string(
      INPUT "${file}"
      NAME "${base}Source"
      SOURCE_OUTPUT source
      HEADER_OUTPUT header)
    list(APPEND sources "${source}")
    list(APPEND headers "${header}")
  endforeach ()
  set("${sources_var}" "${sources}" PARENT_SCOPE)
  set("${headers_var}" "${headers}" PARENT_SCOPE)
endfunction ()
