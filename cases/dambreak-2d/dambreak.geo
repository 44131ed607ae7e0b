// 2D dam break of Martin & Moyce (1952), n^2 = 2: a water column a = 2.25 in (0.05715 m)
// wide and 2a high at the left end of a dry tank 8a long and 4a high. Physical groups as
// DESIGN.md names them: surface "water", the tank's curves "wall" (no-slip).
// h: the element size, 20 elements across the column (`make refinement` writes copies with
// 10, 20 and 40).
a = 0.05715;
L = 8 * a;
H = 4 * a;
h = a / 20;
Point(1) = {0, 0, 0, h};
Point(2) = {a, 0, 0, h};
Point(3) = {a, 2 * a, 0, h};
Point(4) = {0, 2 * a, 0, h};
Point(5) = {L, 0, 0, h};
Point(6) = {L, H, 0, h};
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
