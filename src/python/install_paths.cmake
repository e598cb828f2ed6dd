# Run by cmake --install: the Python package into the interpreter's package folder for the
# prefix (its purelib: Debian's python3 reads /usr/local/lib/python3.X/dist-packages for
# /usr/local and /usr/lib/python3/dist-packages for /usr), and _paths.py telling it where the
# installed library is.
set(prefix "${CMAKE_INSTALL_PREFIX}")
if(SINEW_PY_INSTALL_DIR)
  set(pydir "${prefix}/${SINEW_PY_INSTALL_DIR}")
elseif(SINEW_PYTHON3)
  execute_process(COMMAND "${SINEW_PYTHON3}" -c "
import os, sys, sysconfig
p = os.path.normpath(sys.argv[1])
s = sysconfig.get_scheme_names()
if p == '/usr/local' and 'posix_local' in s:
    print(sysconfig.get_path('purelib', 'posix_local', {'base': '/usr', 'platbase': '/usr'}))
elif p == '/usr' and 'deb_system' in s:
    print(sysconfig.get_path('purelib', 'deb_system', {'base': '/usr', 'platbase': '/usr'}))
else:
    print(sysconfig.get_path('purelib', 'posix_prefix', {'base': p, 'platbase': p}))
" "${prefix}" OUTPUT_VARIABLE purelib OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0 OR NOT purelib)
    message(FATAL_ERROR "sinew: ${SINEW_PYTHON3} could not name its package folder for ${prefix}")
  endif()
  set(pydir "${purelib}/sinew")
else()
  set(pydir "${prefix}/lib/python3/dist-packages/sinew")
endif()
set(dest "$ENV{DESTDIR}${pydir}")
file(MAKE_DIRECTORY "${dest}")
foreach(f ${SINEW_PY_FILES})
  if(NOT f STREQUAL "_paths.py")
    file(INSTALL "${SINEW_PY_SRC}/${f}" DESTINATION "${dest}")
  endif()
endforeach()
file(WRITE "${dest}/_paths.py" "# written by cmake --install: where the package finds libsinew-sim\nLIBDIR = '${prefix}/${SINEW_INSTALL_LIBDIR}'\n")
message(STATUS "Installing: ${dest}/_paths.py")
