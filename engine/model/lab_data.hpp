#pragma once
// The paper's published data for the laboratory SCOLE (Tables 1-3 and Sec. IX.A),
// transcribed from docs/reference/paper-values.json (a test checks they agree).
#include "engine/common/geometry.hpp"
#include "engine/fem/beam_element.hpp"

namespace scole::lab {

inline const BeamSection kCable{2.0, 8.0, 3.3120e6, 0.01160, 1.211e-4};
inline const BeamSection kMast{1648.0, 1263.0, 3.9714e6, 0.01391, 8.302e-4};
inline const BeamSection kAntenna{557.0, 411.65, 1.3397e6, 0.00475, 8.327e-4};

inline constexpr double kMastLength = 10.0;
inline constexpr double kAntennaTube = 2.0;
inline constexpr double kCableLength = 11.0;
inline constexpr double kTipMass = 0.01719;   // antenna-mast attachment
inline constexpr double kHubMass = 0.004201;  // antenna hub
inline constexpr double kPlateMass = 13.85;
inline constexpr double kTotalMass = 23.884;

struct PointMass {
  const char* name;
  double mass;
  double x, y, z;
};
inline constexpr PointMass kShuttleMasses[3] = {
    {"stack 1", 4.3478, -0.8177, -1.5312, 1.4895},
    {"stack 2", 4.3478, -0.8021, 1.5625, 1.4895},
    {"CMG", 1.064, 3.0938, -0.0625, 0.6615},
};

inline const Vector3d kRigidMassCenter{-0.15385586, 0.011609637, 0.48217069};
inline const Vector3d kMastAttachment{-0.15385586, 0.011609637, -0.375};
inline const Vector3d kTrueMassCenter{-0.15456184, 0.010386841, 0.48172838};
inline const Vector3d kUniversalJoint{-0.15456184, 0.010386841, 0.49366246};

// Whole-structure inertia about the joint B (slug ft^2), standard tensor convention.
inline Matrix3d inertia_about_joint() {
  Matrix3d I;
  I << 65.9409, -0.006082, 7.4305, -0.006082, 89.0227, 2.1118, 7.4305, 2.1118, 87.5150;
  return I;
}

inline constexpr double kStandardGravity = 32.174;  // ft/s^2

}  // namespace scole::lab
