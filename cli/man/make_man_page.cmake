# Makes trajex.1 from the built program with help2man, at build time:
#   cmake -DHELP2MAN=... -DTRAJEX=<trajex> -DOUTPUT=<trajex.1> -P make_man_page.cmake
# help2man reads `trajex --help` and `--version`; it knows nothing of subcommands, so each
# subcommand's own --help goes into a SUBCOMMANDS section through an include file. Both come
# from the program itself, so the page cannot describe options the program no longer has.

foreach(var HELP2MAN TRAJEX OUTPUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "make_man_page.cmake: -D${var}=... is missing")
  endif()
endforeach()

execute_process(COMMAND ${TRAJEX} --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "make_man_page.cmake: ${TRAJEX} --help failed (${rc})")
endif()

# The subcommands are the first words of the indented lines after "Subcommands:".
string(REGEX REPLACE ".*\nSubcommands:\n" "" listing "${help}")
string(REGEX MATCHALL "(^|\n)  [a-z][a-z0-9-]*" subcommands "${listing}")

# Text as it is shown, in roff: no escapes or requests taken from the help text.
function(roff_verbatim text out)
  string(REPLACE "\\" "\\e" text "${text}")
  string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" text "${text}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

set(include_text "[SUBCOMMANDS]\nEach subcommand has its own options; \\fBtrajex\\fR \\fIsubcommand\\fR \\fB\\-\\-help\\fR prints them.\n")
foreach(sub IN LISTS subcommands)
  string(STRIP "${sub}" sub)
  execute_process(COMMAND ${TRAJEX} ${sub} --help OUTPUT_VARIABLE sub_help RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "make_man_page.cmake: ${TRAJEX} ${sub} --help failed (${rc})")
  endif()
  roff_verbatim("${sub_help}" sub_help)
  string(APPEND include_text ".SS \"trajex ${sub}\"\n.nf\n${sub_help}.fi\n")
endforeach()
string(APPEND include_text "[SEE ALSO]\nThe README of trajex describes the methods, the file formats and the desktop application, \\fBtrajex\\-gui\\fR.\n")

set(include_file ${OUTPUT}.include)
file(WRITE ${include_file} "${include_text}")
execute_process(
  COMMAND ${HELP2MAN} --no-info
          "--name=load, analyse and stylise motion-capture takes"
          --locale=C.UTF-8 --section=1 --include=${include_file} --output=${OUTPUT}.tmp ${TRAJEX}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "make_man_page.cmake: help2man failed (${rc})")
endif()
file(RENAME ${OUTPUT}.tmp ${OUTPUT})
