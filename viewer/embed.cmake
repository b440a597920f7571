# Embeds viewer/view.html, with viewer/view3d.js (a spatial run's picture) at its
# /*__FLEXSIM_VIEW3D__*/ line, into a C++ source (the flexsim executable writes it into view.html):
#   cmake -DIN=viewer/view.html -DOUT=build/view_template.cpp -P viewer/embed.cmake
# The text goes in as chunks of raw string literals (a compiler may limit one literal's length).
file(READ "${IN}" text)
get_filename_component(dir "${IN}" DIRECTORY)
file(READ "${dir}/view3d.js" view3d)
string(FIND "${text}" "/*__FLEXSIM_VIEW3D__*/" at)
if(at LESS 0)
  message(FATAL_ERROR "${IN}: no /*__FLEXSIM_VIEW3D__*/ line for viewer/view3d.js")
endif()
string(REPLACE "/*__FLEXSIM_VIEW3D__*/\n" "${view3d}" text "${text}")
string(LENGTH "${text}" n)
set(body "")
set(i 0)
while(i LESS n)
  string(SUBSTRING "${text}" ${i} 8000 chunk)
  string(APPEND body "    R\"FLEXSIM_VIEW(${chunk})FLEXSIM_VIEW\"\n")
  math(EXPR i "${i} + 8000")
endwhile()
file(WRITE "${OUT}" "// Generated from viewer/view.html and viewer/view3d.js by viewer/embed.cmake. Do not edit.\n"
                    "namespace flexsim::cli {\nextern const char* const kViewTemplate;\n"
                    "const char* const kViewTemplate =\n${body};\n}  // namespace flexsim::cli\n")
