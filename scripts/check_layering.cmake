# Checks that includes between our libraries point one way.
#
#   cmake -DROOT=<repo root> -P scripts/check_layering.cmake
#
# Scans every .h, .hpp, .cpp and .cpp.in file under ROOT's library dirs (those
# that exist; build*/ and tests/ are not library dirs and are not scanned),
# reads each line of the form  #include "<dir>/..."  whose <dir> is one of ours
# and reports each one the table below does not allow, as
#   FILE:LINE: <dir> may not include "<header>" (allowed: ...)
# with FILE relative to ROOT, then the one-line summary
#   layering: N files, M includes checked, K violations
# and fails (non-zero exit) when K > 0.
# Lines inside /* */ comments or #if 0 blocks are checked like any other;
# // comments are not (the line must start with #include).
cmake_minimum_required(VERSION 3.18)

# The layering table. It mirrors the README's layering table: one line per
# dir, "<dir>: <the dirs of ours it may include besides itself>", "*" meaning
# everything. "agents/*" is a learned agent in a subdirectory agents/<name>/.
set(layering_table
  "core:"
  "sim: core"
  "scenes: core sim"
  "nav: core sim"
  "episodes: core sim nav"
  "metrics: core"
  "agents: core sim"
  "demos: core sim nav agents episodes"
  "learn: core demos"
  "agents/*: core sim agents demos learn"
  "eval: core sim scenes nav episodes metrics agents"
  "apps: *"
  "python: *"
  "tests: *"
)
# The library dirs scanned, and every dir whose headers count as ours.
set(library_dirs core sim scenes nav episodes metrics agents demos learn eval apps python)
set(our_dirs ${library_dirs} tests)

if(NOT DEFINED ROOT OR ROOT STREQUAL "")
  message(FATAL_ERROR "usage: cmake -DROOT=<repo root> -P check_layering.cmake")
endif()
get_filename_component(root "${ROOT}" ABSOLUTE)
if(NOT IS_DIRECTORY "${root}")
  message(FATAL_ERROR "layering: ROOT is not a directory: ${root}")
endif()

# allowed_<row>: the dirs row <row> may include, itself added; allowed_all_<row>
# when it may include everything.
foreach(entry IN LISTS layering_table)
  if(NOT entry MATCHES "^([a-z_]+(/\\*)?):(.*)$")
    message(FATAL_ERROR "layering: bad table line \"${entry}\"")
  endif()
  set(row "${CMAKE_MATCH_1}")
  string(STRIP "${CMAKE_MATCH_3}" deps)
  separate_arguments(deps UNIX_COMMAND "${deps}")
  if(row STREQUAL "agents/*")
    set(key agents_sub)
  else()
    set(key ${row})
  endif()
  set(desc_${key} "none")
  if(deps)
    list(JOIN deps ", " desc_${key})
  endif()
  set(all_${key} FALSE)
  if(deps STREQUAL "*")
    set(all_${key} TRUE)
    set(desc_${key} "everything")
  endif()
  set(allowed_${key} ${deps})
  if(NOT row STREQUAL "agents/*")
    list(APPEND allowed_${key} ${row})
  endif()
  set(have_${key} TRUE)
endforeach()
foreach(dir IN LISTS library_dirs)
  if(NOT have_${dir})
    message(FATAL_ERROR "layering: library dir ${dir} has no line in the table")
  endif()
endforeach()

set(files "")
set(found_dir FALSE)
foreach(dir IN LISTS library_dirs)
  if(IS_DIRECTORY "${root}/${dir}")
    set(found_dir TRUE)
    file(GLOB_RECURSE dir_files LIST_DIRECTORIES false RELATIVE "${root}"
      "${root}/${dir}/*.h" "${root}/${dir}/*.hpp"
      "${root}/${dir}/*.cpp" "${root}/${dir}/*.cpp.in")
    list(APPEND files ${dir_files})
  endif()
endforeach()
if(NOT found_dir)
  string(JOIN " " names ${library_dirs})
  message(FATAL_ERROR "layering: none of the library dirs (${names}) exists under ${root}")
endif()
list(REMOVE_DUPLICATES files)
list(SORT files)

set(n_files 0)
set(n_includes 0)
set(n_violations 0)
foreach(file IN LISTS files)
  math(EXPR n_files "${n_files} + 1")
  # Which row of the table: the top-level dir, or agents/* for a file in a
  # subdirectory of agents/.
  string(REGEX MATCH "^[^/]+" dir "${file}")
  set(key ${dir})
  set(who ${dir})
  if(file MATCHES "^agents/([^/]+)/")
    set(key agents_sub)
    set(who "agents/${CMAKE_MATCH_1}")
  endif()

  # One list element per line: neutralize the characters that mean something
  # to CMake lists, then split at newlines (empty lines are kept, so the
  # element's index is the line number).
  file(READ "${root}/${file}" text)
  if(NOT text MATCHES "#[ \t]*include")
    continue()
  endif()
  string(REPLACE "\r" "" text "${text}")
  foreach(ch "\\" ";" "[" "]")
    string(REPLACE "${ch}" "_" text "${text}")
  endforeach()
  string(REPLACE "\n" ";" lines "${text}")
  set(line_no 0)
  foreach(line IN LISTS lines)
    math(EXPR line_no "${line_no} + 1")
    if(NOT line MATCHES "^[ \t]*#[ \t]*include[ \t]*\"(([^\"/]+)/[^\"]*)\"")
      continue()
    endif()
    set(header "${CMAKE_MATCH_1}")
    set(target "${CMAKE_MATCH_2}")
    if(NOT target IN_LIST our_dirs)
      continue()
    endif()
    math(EXPR n_includes "${n_includes} + 1")
    if(all_${key} OR target IN_LIST allowed_${key})
      continue()
    endif()
    math(EXPR n_violations "${n_violations} + 1")
    message(NOTICE "${file}:${line_no}: ${who} may not include \"${header}\" (allowed: ${desc_${key}})")
  endforeach()
endforeach()

set(summary "layering: ${n_files} files, ${n_includes} includes checked, ${n_violations} violations")
message(NOTICE "${summary}")
if(n_violations GREATER 0)
  message(FATAL_ERROR "layering violations under ${root} (the table is in scripts/check_layering.cmake)")
endif()
