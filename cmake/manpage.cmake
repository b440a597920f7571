# The man page flexsim(1): the text of `flexsim --help` (generated from main.cpp's command table)
# in roff, so that the page and the help never differ.
#   cmake -DFLEXSIM=path/to/flexsim -DVERSION=0.1 -DOUT=flexsim.1 -P manpage.cmake
execute_process(COMMAND ${FLEXSIM} --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FLEXSIM} --help: exit status ${rc}")
endif()
# roff: a backslash is \e, a minus \- (an ASCII hyphen when copied), a line may not start with . or '
string(REPLACE "\\" "\\e" help "${help}")
string(REPLACE "-" "\\-" help "${help}")
string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" help "${help}")
string(REGEX MATCH "^usage: ([^\n]*)\n" first "${help}")
set(synopsis "${CMAKE_MATCH_1}")
string(LENGTH "${first}" skip)
string(SUBSTRING "${help}" ${skip} -1 body)
file(WRITE ${OUT} ".TH FLEXSIM 1 \"\" \"flexsim ${VERSION}\" \"User Commands\"
.SH NAME
flexsim \\- planar dynamics of orbiting flexible space manipulators
.SH SYNOPSIS
${synopsis}
.SH COMMANDS
.nf
${body}.fi
.SH SEE ALSO
The README and docs/ (installed under share/doc/flexsim/), the scenes under share/flexsim/scenes/.
")
