// Files `bodyskel extract` writes for one mesh. Every file is written atomically
// (temporary name, then rename), so a failed or killed run leaves no half-written result;
// joints.json is written last, so its presence means the whole result is complete.
#pragma once

#include "core/mesh.h"
#include "pipeline/extract.h"

#include <nlohmann/json.hpp>

#include <string>

namespace bodyskel {

struct OutputOptions {
  bool glb = true;      // <stem>.glb, rigged glTF binary
  bool dae = true;      // <stem>.dae, rigged Collada
  bool bvh = true;      // <stem>.bvh, rest skeleton
  bool svg = true;      // preview.svg
  bool debug = false;   // labels.ply (parts coloured) and slice_profile.json
  std::string naming = "bodyskel";  // joint names in the rigged files: bodyskel, mixamo, smpl
  std::string stem = "rig";         // file stem of the rigged files
};

// joints.json content: {"joints", "parents", "units", "up_axis", "frame", "warnings",
// "timings", ...}, coordinates in the input's frame and units.
nlohmann::json joints_json(const Mesh& mesh, const ExtractResult& result);

// Writes curve_skeleton.obj, curve_skeleton.json, the rigged files and previews asked for,
// then joints.json, into out_dir (created if missing). Throws OutputError.
void write_outputs(const std::string& out_dir, const Mesh& mesh, const ExtractResult& result,
                   const OutputOptions& options);

}  // namespace bodyskel
