#include "preproc/gmsh_session.hpp"


namespace slidewave::preproc {

GmshSession::GmshSession() {
  gmsh::initialize(0, nullptr, /*readConfigFiles=*/false);
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::option::setNumber("General.Verbosity", 2);
  gmsh::logger::start();
  // One thread: gmsh's meshers are deterministic only when serial.
  gmsh::option::setNumber("General.NumThreads", 1);
  gmsh::option::setNumber("Mesh.MaxNumThreads1D", 1);
  gmsh::option::setNumber("Mesh.MaxNumThreads2D", 1);
  gmsh::option::setNumber("Mesh.MaxNumThreads3D", 1);
}

GmshSession::~GmshSession() {
  gmsh::logger::stop();
  gmsh::finalize();
}

std::vector<std::string> GmshSession::errors() const {
  std::vector<std::string> log;
  gmsh::logger::get(log);
  std::vector<std::string> errors;
  for (const auto& line : log)
    if (line.rfind("Error", 0) == 0) errors.push_back(line);
  return errors;
}

void GmshSession::write_msh_atomically(const std::filesystem::path& target, formats::Overwrite overwrite) const {
  gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
  gmsh::option::setNumber("Mesh.Binary", 0);
  gmsh::option::setNumber("Mesh.SaveAll", 0);
  gmsh::option::setNumber("Mesh.SaveParametric", 0);
  formats::atomic_write(target, overwrite, [](const std::filesystem::path& temporary) {
    gmsh::write(temporary.string());  // the temporary keeps the .msh extension gmsh needs
  });
}

}  // namespace slidewave::preproc
