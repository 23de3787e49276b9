# Checks that includes between our libraries point one way.
#
#   cmake -DROOT=<repo root> -P scripts/check_layering.cmake
#
# Scans every .h, .hpp, .cpp and .cpp.in file under ROOT's library dirs (those
# that exist; build*/ and tests/ are not library dirs and are not scanned),
# reads each line of the form  #include "<dir>/..."  whose <dir> is one of ours
# and reports each one the rules below do not allow, as
#   FILE:LINE: <who> may not include "<header>" (<why>)
# with FILE relative to ROOT, then the one-line summary
#   layering: N files, M includes checked, K violations
# and fails (non-zero exit) when K > 0. The rules:
#  - the table below: which of our dirs a dir may include;
#  - agents/<x>/ (a learned agent) never includes another agent's
#    agents/<y>/: what two agents share lives in a shared target
#    (perception/, learn/, the agents/ API); nor does any other library dir
#    but apps/ and python/;
#  - an agent's runtime code never includes its training code
#    (agents/<x>/train/);
#  - the public headers of the dirs in json_free_dirs never include
#    nlohmann-json or yaml-cpp (config structs are parsed in .cpp files);
#  - when ROOT has a README.md with a "| dir | library | holds | may include |"
#    table, each of its rows agrees with the table below.
# Lines inside /* */ comments or #if 0 blocks are checked like any other;
# // comments are not (the line must start with #include).
cmake_minimum_required(VERSION 3.18)

# The layering table, mirrored by the README's layering table: one line per
# dir, "<dir>: <the dirs of ours it may include besides itself>", "*" meaning
# everything. "agents/*" is a learned agent's runtime code in agents/<name>/,
# "agents/*/train" its training pipeline in agents/<name>/train/; each may
# include its own agent's dir besides these.
set(layering_table
  "core:"
  "sim: core"
  "scenes: core sim"
  "nav: core sim"
  "episodes: core sim nav"
  "metrics: core"
  "agents: core sim"
  "perception: core sim"
  "demos: core sim scenes nav episodes agents"
  "learn: core"
  "agents/*: core sim agents perception learn"
  "agents/*/train: core sim scenes nav episodes metrics agents perception learn demos eval"
  "eval: core sim scenes nav episodes metrics agents"
  "apps: *"
  "python: *"
  "tests: *"
)
# The library dirs scanned, and every dir whose headers count as ours.
set(library_dirs core sim scenes nav episodes metrics agents perception demos learn eval apps python)
set(our_dirs ${library_dirs} tests)
# Dirs whose headers may not include nlohmann-json or yaml-cpp. Learned
# agents, their training, learn/ and demos/ may: their manifests and training
# requests are JSON documents that callers hand on whole.
set(json_free_dirs core sim scenes nav episodes metrics agents perception eval)
# ... but for the JSON reader itself, whose interface is nlohmann's types.
set(json_headers core/Json.h)
# Dirs that may include a learned agent's agents/<name>/ headers.
set(agent_users apps python tests)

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
  if(NOT entry MATCHES "^([a-z_]+(/\\*(/train)?)?):(.*)$")
    message(FATAL_ERROR "layering: bad table line \"${entry}\"")
  endif()
  set(row "${CMAKE_MATCH_1}")
  string(STRIP "${CMAKE_MATCH_4}" deps)
  separate_arguments(deps UNIX_COMMAND "${deps}")
  string(REPLACE "/*/train" "_train" key "${row}")
  string(REPLACE "/*" "_sub" key "${key}")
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
  if(NOT row MATCHES "/")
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
macro(violation file line_no who header why)
  math(EXPR n_violations "${n_violations} + 1")
  message(NOTICE "${file}:${line_no}: ${who} may not include \"${header}\" (${why})")
endmacro()
foreach(file IN LISTS files)
  math(EXPR n_files "${n_files} + 1")
  # Which row of the table: the top-level dir; agents/* for a learned
  # agent's file in agents/<name>/, agents/*/train for its training code.
  string(REGEX MATCH "^[^/]+" dir "${file}")
  set(key ${dir})
  set(who ${dir})
  set(agent "")
  if(file MATCHES "^agents/([^/]+)/")
    set(agent "${CMAKE_MATCH_1}")
    set(key agents_sub)
    set(who "agents/${agent}")
    if(file MATCHES "^agents/[^/]+/train/")
      set(key agents_train)
      set(who "agents/${agent}/train")
    endif()
  endif()
  set(is_header FALSE)
  if(file MATCHES "\\.(h|hpp)$")
    set(is_header TRUE)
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
    if(is_header AND NOT agent AND dir IN_LIST json_free_dirs AND NOT file IN_LIST json_headers AND
       line MATCHES "^[ \t]*#[ \t]*include[ \t]*<((nlohmann|yaml-cpp)/[^>]*)>")
      math(EXPR n_includes "${n_includes} + 1")
      violation("${file}" ${line_no} "${who}" "${CMAKE_MATCH_1}"
                "a public header of ${dir}/: nlohmann-json and yaml-cpp stay in .cpp files")
      continue()
    endif()
    if(NOT line MATCHES "^[ \t]*#[ \t]*include[ \t]*\"(([^\"/]+)/[^\"]*)\"")
      continue()
    endif()
    set(header "${CMAKE_MATCH_1}")
    set(target "${CMAKE_MATCH_2}")
    if(NOT target IN_LIST our_dirs)
      continue()
    endif()
    math(EXPR n_includes "${n_includes} + 1")
    if(NOT (all_${key} OR target IN_LIST allowed_${key} OR (agent AND header MATCHES "^agents/${agent}/")))
      violation("${file}" ${line_no} "${who}" "${header}" "allowed: ${desc_${key}}")
      continue()
    endif()
    # A learned agent's own headers: only itself and the agent users see them.
    if(header MATCHES "^agents/([^/]+)/")
      set(owner "${CMAKE_MATCH_1}")
      if(agent AND NOT owner STREQUAL agent)
        violation("${file}" ${line_no} "${who}" "${header}"
                  "another agent's header: what agents share lives in perception/, learn/ or the agents/ API")
      elseif(NOT agent AND NOT dir IN_LIST agent_users)
        violation("${file}" ${line_no} "${who}" "${header}" "a learned agent's header: only its own code, apps/, python/ and tests/ see it")
      elseif(agent AND NOT key STREQUAL "agents_train" AND header MATCHES "^agents/${agent}/train/")
        violation("${file}" ${line_no} "${who}" "${header}" "training code: an agent's runtime never includes its train/")
      endif()
    endif()
  endforeach()
endforeach()

# The README's layering table must say what the table above says.
set(readme "${root}/README.md")
set(n_readme_rows 0)
if(EXISTS "${readme}")
  file(STRINGS "${readme}" readme_lines REGEX "^\\| `[a-z_<>/]+/` \\|")
  foreach(line IN LISTS readme_lines)
    # | `dir/` | library | holds | may include |
    string(REGEX REPLACE "^\\| `([a-z_<>/]+)/` \\|.*\\| ([^|]*) \\|$" "\\1;\\2" parts "${line}")
    list(LENGTH parts n_parts)
    if(NOT n_parts EQUAL 2)
      continue()
    endif()
    list(GET parts 0 rdir)
    list(GET parts 1 rdeps)
    string(REGEX REPLACE "^agents/[a-z_<>]+/train$" "agents_train" rkey "${rdir}")
    string(REGEX REPLACE "^agents/[a-z_<>]+$" "agents_sub" rkey "${rkey}")
    if(NOT have_${rkey})
      continue()  # results/, models/, tests/ rows and the like
    endif()
    math(EXPR n_readme_rows "${n_readme_rows} + 1")
    string(STRIP "${rdeps}" rdeps)
    if(rdeps STREQUAL "-")
      set(rdeps "none")
    endif()
    if(NOT rdeps STREQUAL desc_${rkey})
      math(EXPR n_violations "${n_violations} + 1")
      message(NOTICE "README.md: the row of `${rdir}/` says it may include \"${rdeps}\"; scripts/check_layering.cmake says \"${desc_${rkey}}\"")
    endif()
  endforeach()
endif()

set(summary "layering: ${n_files} files, ${n_includes} includes checked, ${n_readme_rows} README rows, ${n_violations} violations")
message(NOTICE "${summary}")
if(n_violations GREATER 0)
  message(FATAL_ERROR "layering violations under ${root} (the table is in scripts/check_layering.cmake)")
endif()
