# HELESHAW_PYTHON: a Python 3 that has numpy, matplotlib and pytest.
# The python3 first on PATH may be a pyenv or conda build without them, while
# Debian's python3-numpy and python3-matplotlib install for /usr/bin/python3:
# try, in order, -DHELESHAW_PYTHON / $HELESHAW_PYTHON, /usr/bin/python3, python3 on PATH.
set(_candidates)
if(HELESHAW_PYTHON)
  list(APPEND _candidates "${HELESHAW_PYTHON}")
endif()
if(DEFINED ENV{HELESHAW_PYTHON})
  list(APPEND _candidates "$ENV{HELESHAW_PYTHON}")
endif()
list(APPEND _candidates /usr/bin/python3)
find_program(_path_python3 python3)
if(_path_python3)
  list(APPEND _candidates "${_path_python3}")
endif()
unset(_found)
foreach(py IN LISTS _candidates)
  execute_process(COMMAND "${py}" -c "import numpy, matplotlib, pytest"
    RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(rc EQUAL 0)
    set(_found "${py}")
    break()
  endif()
endforeach()
if(NOT _found)
  message(FATAL_ERROR "No Python 3 with numpy, matplotlib and pytest among: ${_candidates}. "
    "On Debian: apt-get install python3-numpy python3-matplotlib python3-pytest "
    "(they install for /usr/bin/python3), or pass -DHELESHAW_PYTHON=/path/to/python3")
endif()
set(HELESHAW_PYTHON "${_found}" CACHE FILEPATH "Python 3 with numpy, matplotlib and pytest" FORCE)
message(STATUS "Analysis Python: ${HELESHAW_PYTHON}")
