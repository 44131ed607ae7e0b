// gmsh keeps one global model per process: a GmshSession owns it for the duration of one
// meshing job (initialize ... finalize), quiet and independent of the user's gmshrc so
// that the same inputs give the same mesh on every machine.
#pragma once

#include <gmsh.h>

#include "formats/atomic_file.hpp"

#include <filesystem>
#include <string>
#include <vector>

#ifndef GMSH_API_VERSION_MAJOR
#error "slidewave needs the gmsh C++ API (gmsh.h with GMSH_API_VERSION)"
#endif
#if GMSH_API_VERSION_MAJOR < 4 || (GMSH_API_VERSION_MAJOR == 4 && GMSH_API_VERSION_MINOR < 8)
#error "slidewave needs gmsh >= 4.8 (Debian 12)"
#endif

namespace slidewave::preproc {

class GmshSession {
 public:
  GmshSession();
  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

  // Errors gmsh logged since the session started (its exceptions carry little text).
  std::vector<std::string> errors() const;

  // MSH 4.1 ASCII, only elements of physical groups (DESIGN.md: mesh.msh), written to a
  // temporary name and renamed when complete.
  void write_msh_atomically(const std::filesystem::path& target, formats::Overwrite overwrite) const;
};

}  // namespace slidewave::preproc
