// Bingham slump on a horizontal bed: a column a = 0.1 m wide and 0.1 m high against the
// left wall spreads to the right until its yield stress holds it. Tank 0.8 m long, walls
// 0.2 m high. Physical groups: surface "landslide", curves "wall" (no-slip floor, far wall) and
// "slip" (the left wall: free slip, the symmetry plane of the lubrication solution).
a = 0.1; b = 0.1; L = 0.8; W = 0.2;
h = a / 20;
Point(1) = {0, 0, 0, h};
Point(2) = {a, 0, 0, h};
Point(3) = {a, b, 0, h};
Point(4) = {0, b, 0, h};
Point(5) = {L, 0, 0, 2 * h};
Point(6) = {L, W, 0, 2 * h};
Point(7) = {0, W, 0, h};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Line(5) = {2, 5};
Line(6) = {5, 6};
Line(7) = {7, 4};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Physical Surface("landslide") = {1};
Physical Curve("wall") = {1, 5, 6};   // no-slip floor and far wall
Physical Curve("slip") = {4, 7};      // the wall the column leans on: a symmetry plane of the lubrication solution
