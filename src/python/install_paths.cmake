# Run by cmake --install: tell the installed Python package where the installed library is.
set(paths "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}/${SINEW_PY_INSTALL_DIR}/_paths.py")
file(WRITE "${paths}" "# written by cmake --install: where the package finds libsinew-sim\nLIBDIR = '${CMAKE_INSTALL_PREFIX}/${SINEW_INSTALL_LIBDIR}'\n")
message(STATUS "Installing: ${paths}")
