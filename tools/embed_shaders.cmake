# Embeds the GLSL files of shaders/ into a C++ source at build time, so that the executable needs no
# shader files at run time, wherever it is run from. Run as:
#   cmake -DOUTPUT=embedded_shaders.cpp -DSHADERS="a.vert|a.frag" -P embed_shaders.cmake
string(REPLACE "|" ";" SHADERS "${SHADERS}")
set(body "")
foreach(file IN LISTS SHADERS)
  file(READ "${file}" source)
  string(FIND "${source}" ")glsl\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${file} contains the raw-string delimiter )glsl\"")
  endif()
  get_filename_component(name "${file}" NAME)
  string(APPEND body "    {\"${name}\", R\"glsl(${source})glsl\"},\n")
endforeach()
file(WRITE "${OUTPUT}.new"
  "// Generated from shaders/ by tools/embed_shaders.cmake: do not edit.\n"
  "#include \"render/shader_program.hpp\"\n\n"
  "namespace tubeswarm {\n\n"
  "const std::vector<EmbeddedShader>& embedded_shaders() {\n"
  "  static const std::vector<EmbeddedShader> shaders = {\n${body}  };\n"
  "  return shaders;\n}\n\n}  // namespace tubeswarm\n")
file(COPY_FILE "${OUTPUT}.new" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.new")
