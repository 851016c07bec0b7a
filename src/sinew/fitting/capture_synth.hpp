#pragma once
/// @file
/// Synthetic capture: probe measurements of a scene's (ground-truth, possibly heterogeneous)
/// material, simulated quasi-statically, with surface markers and Gaussian noise.

#include <cstdint>
#include <filesystem>

#include <sinew/fitting/measurements.hpp>
#include <sinew/scene/scene.hpp>

namespace sinew::fitting {

struct CaptureOptions {
    int measurements = 4;      ///< probe sites, spread over the free surface (farthest-point order)
    int markers = 40;          ///< surface markers shared by all measurements (those under a probe are left out)
    double noise = 0.01;       ///< σ of the marker noise as a fraction of the probe displacement, and
                               ///< of the force noise as a fraction of the force
    double depth = 0.03;       ///< probe displacement, as a fraction of the bounding-box diagonal
    double radius = 0.08;      ///< probe footprint radius, as a fraction of the bounding-box diagonal
    std::uint64_t seed = 1;
};

/// Simulates the probe measurements, writes them into `directory` (measurements.json, one
/// markers_NNN.csv each, and ground_truth.vtu with the scene's Young's modulus per tet) and
/// returns them. The uncertainty written is the noise's σ, or 10⁻³ of the displacement (of
/// the force) when the noise is zero.
MeasurementSet capture_synth(const scene::Scene& scene, const CaptureOptions& options,
                             const std::filesystem::path& directory);

}  // namespace sinew::fitting
