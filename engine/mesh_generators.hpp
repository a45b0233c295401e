#pragma once
// Generated contact bodies (docs/equations.md §2). All are closed, outward-wound meshes in the body frame.
#include "engine/mesh.hpp"

namespace scm {

// Flat cylindrical bevameter probe: bottom disc at z = 0 centred on the origin, top at
// z = height. The bottom is meshed in rings spaced <= interiorSpacing (so the paper's
// columns method finds a vertex in most grid columns); the rim has rimSegments sides.
TriangleMesh makeProbe(double diameter, double height, int rimSegments, double interiorSpacing);

// Rectangular plate lx x ly (x, y), bottom at z = 0 meshed at <= spacing, top at z = height.
TriangleMesh makePlate(double lx, double ly, double height, double spacing);

// Hemispherical foot of the given radius [m]: its lowest point at the origin, the dome up to
// its equator at z = radius, closed there by a flat disc. `segments` around, `rings` from the
// bottom to the equator.
TriangleMesh makeHemisphere(double radius, int segments, int rings);

// Cylindrical wheel rolling along x: axis along y through the origin.
TriangleMesh makeWheel(double radius, double width, int segments, int widthSegments);

// Wheel with `count` straight grousers of the given height and thickness [m] on its rim.
TriangleMesh makeGrouserWheel(double radius, double width, int segments, int widthSegments, int count,
                              double grouserHeight, double grouserThickness);

}  // namespace scm
