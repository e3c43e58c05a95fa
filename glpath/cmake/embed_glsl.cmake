# cmake -P: flattens a GLSL file's #include "..." lines (searched in INCLUDE_DIRS, a
# ;-list) into OUT_GLSL, for glslangValidator and for the driver (which has no #include),
# and writes OUT_HEADER, a C++ header holding that text as the constant VAR.
cmake_minimum_required(VERSION 3.22)

# Read whole, not by lines: CMake lists would split GLSL's semicolons.
function(flatten file depth out_var)
  if(depth GREATER 8)
    message(FATAL_ERROR "${file}: #include nested too deep")
  endif()
  file(READ "${file}" text)
  string(REGEX REPLACE "[ \t]*#extension GL_GOOGLE_include_directive[^\n]*\n" "" text "${text}")
  get_filename_component(dir "${file}" DIRECTORY)
  string(REGEX MATCHALL "#include \"[^\"]+\"" includes "${text}")
  foreach(line IN LISTS includes)
    string(REGEX REPLACE "#include \"([^\"]+)\"" "\\1" name "${line}")
    set(found "")
    foreach(d IN LISTS dir INCLUDE_DIRS)
      if(NOT found AND EXISTS "${d}/${name}")
        set(found "${d}/${name}")
      endif()
    endforeach()
    if(NOT found)
      message(FATAL_ERROR "${file}: cannot find #include \"${name}\"")
    endif()
    math(EXPR next "${depth} + 1")
    flatten("${found}" ${next} inner)
    string(REPLACE "${line}" "${inner}" text "${text}")
  endforeach()
  set(${out_var} "${text}" PARENT_SCOPE)
endfunction()

flatten("${IN}" 0 flat)
file(WRITE "${OUT_GLSL}" "${flat}")
file(WRITE "${OUT_HEADER}"
     "// Generated from ${IN} by glpath/cmake/embed_glsl.cmake; do not edit.\n#pragma once\n"
     "inline constexpr char ${VAR}[] = R\"glsl(${flat})glsl\";\n")
