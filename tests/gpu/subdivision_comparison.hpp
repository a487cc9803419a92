// A GPU subdivision checked against the CPU reference (vks::subdivide) under the ambiguity
// policy of docs/SUBDIVISION.md, and the mode's guarantee checked on the GPU output itself.
//
// For every decision the GPU takes in float32 (a ceil() of a count, a split |p(u1) - p(u0)|
// > L, a camera-plane test), the comparison runs the GPU's arithmetic again as a running error
// analysis (subdivision_mirror.hpp) and calls the decision ambiguous when the CPU's value lies
// within that bound of the threshold. A segment with no ambiguous decision must match the CPU
// exactly: the same count and u values within their own derived bound (Recursive: the same u
// set, bit for bit); an ambiguous one may differ and is counted (subdivision_report.hpp).
#pragma once

#include <string>
#include <vector>

#include "subdivision_report.hpp"
#include "vkspline/core/spline.hpp"
#include "vkspline/core/subdivision.hpp"
#include "vkspline/gpu/subdivider.hpp"

namespace vks::gpu_test {

// A bounded mode (MaxLength, Flatness, ScreenFlatness): counts and break points against the
// CPU's, every GPU position within the evaluator's bound, and every line within the mode's
// guarantee (chord <= L, or the curve within T of the chord) up to the float32 allowances.
// `label` names the case in failure texts.
SubdivisionReport compare_bounded(const Spline& spline, const SubdivisionOptions& options,
                                  const std::vector<gpu::GpuVertex>& gpu, const std::string& label);

// Recursive: the u set of the test's own recursion in double (itself checked against
// vks::subdivide) outside ambiguous split decisions, positions within the evaluator's bound,
// and the segments at the depth limit.
SubdivisionReport compare_recursive(const Spline& spline, const SubdivisionOptions& options,
                                    const std::vector<gpu::GpuVertex>& gpu,
                                    const gpu::GpuSubdivisionSummary& summary,
                                    const std::string& label);

}  // namespace vks::gpu_test
