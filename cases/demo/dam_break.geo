// 2D dam break of Martin & Moyce (1952), the n^2 = 2 column: a water column a = 2.25 in
// (0.05715 m) wide and 2a high, at the left end of a dry tank. The tank is 8a long and 4a
// high, long enough for the surge front to travel the Z = x/a = 1..4 range of the experiment
// (data/experiments, martin_moyce_1952_*.csv) before it hits the far wall.
// Physical groups as DESIGN.md names them: surface "water", the rigid tank curves "wall".
a = 0.05715;
L = 8 * a;      // tank length
H = 4 * a;      // tank height
h = a / 10;     // element size: 10 elements across the column
Point(1) = {0, 0, 0, h};
Point(2) = {a, 0, 0, h};
Point(3) = {a, 2 * a, 0, h};
Point(4) = {0, 2 * a, 0, h};
Point(5) = {L, 0, 0, h};
Point(6) = {L, H, 0, h};
Point(7) = {0, H, 0, h};
// The column's bottom and left sides are shared with the tank floor and wall, so the water
// nodes and the wall nodes there are the same nodes.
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
