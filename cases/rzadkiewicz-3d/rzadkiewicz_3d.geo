// The Rzadkiewicz et al. (1997) slide in 3D: the 2D section of ../rzadkiewicz-2d
// (x along the tank, z up here) extruded over a flume width W = 0.2 m along y (our choice:
// the setup gives no width). Physical groups: volumes "water", "landslide"; surfaces "wall"
// (slope, floor, far wall: no-slip) and "slip" (the two side walls).
h = 0.0275; W = 0.2;
Point(1) = {-0.4, 0, 2.0, h};
Point(2) = {0.0, 0, 1.6, h};
Point(3) = {0.1, 0, 1.5, h};
Point(4) = {0.75, 0, 1.5, h};
Point(5) = {0.75, 0, 0.85, h};
Point(6) = {1.6, 0, 0.0, h};
Point(7) = {4.0, 0, 0.0, h};
Point(8) = {4.0, 0, 1.6, h};
Point(9) = {4.0, 0, 2.0, h};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 5};
Line(4) = {5, 6};
Line(5) = {6, 7};
Line(6) = {7, 8};
Line(7) = {8, 9};
Line(8) = {8, 2};
Line(9) = {3, 4};
Line(10) = {4, 5};
Curve Loop(1) = {3, -10, -9};
Plane Surface(1) = {1};
Curve Loop(2) = {2, 9, 10, 4, 5, 6, 8};
Plane Surface(2) = {2};
sand[] = Extrude {0, W, 0} { Surface{1}; };
water[] = Extrude {0, W, 0} { Surface{2}; };
dry1[] = Extrude {0, W, 0} { Curve{1}; };
dry7[] = Extrude {0, W, 0} { Curve{7}; };
Coherence;
Physical Volume("landslide") = {sand[1]};
Physical Volume("water") = {water[1]};
// Side walls: the two section planes; the rest of the rigid boundary is no-slip "wall".
Physical Surface("slip") = {1, 2, sand[0], water[0]};
Physical Surface("wall") = {sand[2], water[2], water[5], water[6], water[7], dry1[1], dry7[1]};
