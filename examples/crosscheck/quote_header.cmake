# cmake -DRAW=<flm-cosim output.csv> -DOUTPUT=<model>_ref.csv -P quote_header.cmake
# flm-cosim writes `time,a,b`; the cross-check rules (Appendix B) want the first line's names in
# double quotes: `"time","a","b"`. The data lines are copied unchanged (flm-cosim already writes
# unquoted C floating-point literals, comma separated, no trailing separator).
if(NOT EXISTS "${RAW}")
  message(FATAL_ERROR "quote_header: ${RAW} does not exist (flm-cosim did not write it)")
endif()
file(READ "${RAW}" content)
string(FIND "${content}" "\n" eol)
if(eol LESS 1)
  message(FATAL_ERROR "quote_header: ${RAW} has no header line")
endif()
string(SUBSTRING "${content}" 0 ${eol} header)
math(EXPR body_start "${eol} + 1")
string(SUBSTRING "${content}" ${body_start} -1 body)
if(NOT header MATCHES "^time(,[^,\"]+)+$")
  message(FATAL_ERROR "quote_header: ${RAW}: unexpected header '${header}'")
endif()
string(REPLACE "," "\",\"" header "${header}")
file(WRITE "${OUTPUT}.tmp" "\"${header}\"\n${body}")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
