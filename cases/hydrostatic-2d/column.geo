// A 1 m water column at rest in a brimful 0.5 m wide tank (hydrostatic-2d). Physical groups
// as DESIGN.md names them: surface "water", the tank's floor and sides "wall" (no-slip).
// The walls end at the water line: with walls continuing above it, the remesher's alpha
// shape attaches the free surface to the wall nodes above and the water climbs them
// (README.md: measured with this version).
h = 0.025;
W = 0.5;
H = 1.0;
Point(1) = {0, 0, 0, h};
Point(2) = {W, 0, 0, h};
Point(3) = {W, H, 0, h};
Point(4) = {0, H, 0, h};
Line(1) = {1, 2};   // floor
Line(2) = {2, 3};   // right wall
Line(3) = {3, 4};   // free surface
Line(4) = {4, 1};   // left wall
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Physical Surface("water") = {1};
Physical Curve("wall") = {1, 2, 4};
