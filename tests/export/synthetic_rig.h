// RigInput of a synthetic body (its ground-truth joints and labels), shared by the export
// tests and bench/bench_export.cpp.
#pragma once

#include "datasets_gen/synthetic_body.h"
#include "export/rig.h"

namespace bodyskel::testing {

inline RigInput rig_of(const SyntheticBody& b) {
  RigInput rig;
  rig.mesh = &b.mesh;
  rig.joints = b.joints;
  rig.vertex_part = b.vertex_part;
  rig.up = b.up;
  rig.forward = b.forward;
  rig.declared_up = b.mesh.meta.declared_up;
  rig.unit_meters = b.mesh.meta.unit_meters;
  rig.unit_name = b.mesh.meta.unit_name;
  return rig;
}

}  // namespace bodyskel::testing
