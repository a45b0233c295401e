#pragma once
// The inside part of one square cell whose corners are classified inside/outside and whose
// edges carry the located boundary crossings (marching squares, exact polygon area).
namespace scm::kernels {

struct Vec2 {
  double x = 0.0, y = 0.0;
};

struct CellCut {
  double area = 0.0;    // area of the inside part [m^2]
  double length = 0.0;  // length of the boundary inside the cell [m]
};

// corner[k] counter-clockwise; edge k runs corner[k] -> corner[(k+1)%4]; cross[k] is used
// only where in[k] != in[(k+1)%4]. centreIn resolves the two saddle cases.
CellCut cutCell(const Vec2 corner[4], const bool in[4], const Vec2 cross[4], bool centreIn);

}  // namespace scm::kernels
