// 2D dam break of Koshizuka & Oka (1996): a water column L = 0.146 m wide and 2L high at
// the left end of a square tank 4L x 4L (0.584 m; the geometry of
// data/experiments/koshizuka_oka_1996_front_pysph.csv and of the obstacle variant's table).
// Physical groups as DESIGN.md names them: surface "water", the tank's curves "wall"
// (no-slip, as cases/dambreak-2d); the top is open. h: the element size, 20 elements across
// the column (the case's resolutions set mesh.size instead).
L = 0.146;
W = 4 * L;
H = 4 * L;
h = L / 20;
Point(1) = {0, 0, 0, h};
Point(2) = {L, 0, 0, h};
Point(3) = {L, 2 * L, 0, h};
Point(4) = {0, 2 * L, 0, h};
Point(5) = {W, 0, 0, h};
Point(6) = {W, H, 0, h};
Point(7) = {0, H, 0, h};
Line(1) = {1, 2};   // floor under the column
Line(2) = {2, 3};   // free surface: the column's right side
Line(3) = {3, 4};   // free surface: the column's top
Line(4) = {4, 1};   // left wall along the column
Line(5) = {2, 5};   // floor ahead of the column
Line(6) = {5, 6};   // right wall
Line(7) = {7, 4};   // left wall above the column
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Physical Surface("water") = {1};
Physical Curve("wall") = {1, 4, 5, 6, 7};
