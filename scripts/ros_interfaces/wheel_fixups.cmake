# What building interfaces against the ROS 2 Jazzy wheels from PyPI needs, kept out of site-packages.
# Included right after project() by the generated CMakeLists.txt (scripts/build_ros_interfaces.sh).

# Find our own libraries without LD_LIBRARY_PATH: libraries sit in <prefix>/lib, the Python
# extension modules in <prefix>/lib/pythonX.Y/site-packages/<package>/, three levels below.
# (The wheels' libraries in <venv>/lib are found through the LD_LIBRARY_PATH the wheels'
# ros_wheels_bootstrapper sets when any venv Python starts.)
set(CMAKE_INSTALL_RPATH "$ORIGIN;$ORIGIN/../../..")

# The wheels' exported *__rosidl_generator_py targets list the wheel builder's include folders
# (/opt/python/cp311-cp311/include/python3.11 and its numpy's), which CMake refuses to generate
# against; this machine's Python and numpy headers come in through rosidl_generator_py's own
# Python3::Module and Python3::NumPy. Drop include folders that do not exist here, once every
# find_package() has run (deferred to the end of the CMakeLists).
function(lakecover_drop_missing_include_dirs)
  get_directory_property(_targets IMPORTED_TARGETS)
  foreach(_target IN LISTS _targets)
    get_target_property(_dirs ${_target} INTERFACE_INCLUDE_DIRECTORIES)
    if(NOT _dirs)
      continue()
    endif()
    set(_kept "")
    foreach(_dir IN LISTS _dirs)
      if(_dir MATCHES "^\\$<" OR EXISTS "${_dir}")
        list(APPEND _kept "${_dir}")
      else()
        message(STATUS "wheel fix-up: ${_target}: dropped missing include folder ${_dir}")
      endif()
    endforeach()
    set_target_properties(${_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_kept}")
  endforeach()
endfunction()

# rosidl_typesupport_c finds the typesupport of the running RMW (fastrtps_c, else introspection_c)
# by dlopen() of its bare library name, which searches LD_LIBRARY_PATH but not our RPATH; a library
# already loaded is found by its soname. So make the dispatch libraries load their
# implementations (DT_NEEDED), and nothing outside the process has to point at <prefix>/lib.
function(lakecover_preload_typesupports package)
  foreach(_lang c cpp)
    set(_dispatch ${package}__rosidl_typesupport_${_lang})
    if(NOT TARGET ${_dispatch})
      continue()
    endif()
    foreach(_impl fastrtps introspection)
      set(_target ${package}__rosidl_typesupport_${_impl}_${_lang})
      if(TARGET ${_target})
        target_link_libraries(${_dispatch} PRIVATE ${_target})
      endif()
    endforeach()
    target_link_options(${_dispatch} PRIVATE "LINKER:--no-as-needed")
  endforeach()
endfunction()

cmake_language(DEFER CALL lakecover_drop_missing_include_dirs)
cmake_language(DEFER CALL lakecover_preload_typesupports ${PROJECT_NAME})
