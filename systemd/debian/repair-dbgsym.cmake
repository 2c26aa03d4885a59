# CPack post-build script (CPACK_POST_BUILD_SCRIPTS in systemd/CMakeLists.txt): mends the dbgsym
# package CPack 3.25 makes (CPACK_DEBIAN_DEBUGINFO_PACKAGE), in place, before cpack copies it out:
#  - its md5sums names each file by its absolute staging path (CPack removes the main package's
#    staging directory from the names, not the dbgsym package's own), so dpkg --verify and
#    lintian find none of them: written again, relative, from the files;
#  - it has no /usr/share/doc/<name>-dbgsym: made a link to the main package's directory, as in
#    Debian's dbgsym packages, whose copyright and changelog then cover it (it depends on that
#    package at the same version).
foreach(package_file IN LISTS CPACK_PACKAGE_FILES)
  if(NOT package_file MATCHES "-dbgsym_[^/]*\\.ddeb$")
    continue()
  endif()
  set(root "${CPACK_TOPLEVEL_DIRECTORY}/dbgsym-repair")
  file(REMOVE_RECURSE "${root}")
  execute_process(COMMAND dpkg-deb --raw-extract "${package_file}" "${root}" COMMAND_ERROR_IS_FATAL ANY)

  file(STRINGS "${root}/DEBIAN/control" package REGEX "^Package: ")
  string(REGEX REPLACE "^Package: *" "" package "${package}")
  string(REGEX REPLACE "-dbgsym$" "" main_package "${package}")
  file(MAKE_DIRECTORY "${root}/usr/share/doc")
  file(CREATE_LINK "${main_package}" "${root}/usr/share/doc/${package}" SYMBOLIC)

  file(GLOB_RECURSE files LIST_DIRECTORIES false RELATIVE "${root}" "${root}/*")
  list(FILTER files EXCLUDE REGEX "^DEBIAN/")
  list(SORT files)
  set(md5sums "")
  foreach(f IN LISTS files)
    if(NOT IS_SYMLINK "${root}/${f}")
      file(MD5 "${root}/${f}" sum)
      string(APPEND md5sums "${sum}  ${f}\n")
    endif()
  endforeach()
  file(WRITE "${root}/DEBIAN/md5sums" "${md5sums}")

  execute_process(COMMAND dpkg-deb --root-owner-group --build "${root}" "${package_file}"
                  OUTPUT_QUIET COMMAND_ERROR_IS_FATAL ANY)
  file(REMOVE_RECURSE "${root}")
endforeach()
