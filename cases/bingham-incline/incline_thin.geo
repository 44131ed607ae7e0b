// Bingham layer on a 30 deg incline (stays: H = 0.8 h_c). Coordinates: the bed runs down to the right
// at theta = 30 deg; s is the distance along the bed, n the height above it,
// (x, y) = (s cos(theta) + n sin(theta), -s sin(theta) + n cos(theta)).
// Layer: s in [0.5, 2.5] m, n in [0, H]; bed: s in [0, 6] m. Physical groups of DESIGN:
// surface "landslide" (the mud), curve "wall" (no-slip bed; a Bingham law has no basal angle).
theta = 30 * Pi / 180;
H = 0.09062;          // layer thickness (m); h_c = tau0 / (rho g sin theta) = 0.11327 m
h = H / 10;       // element size
c = Cos(theta); s = Sin(theta);
Point(1) = {0, 0, 0, h};
Point(2) = {0.5 * c, -0.5 * s, 0, h};
Point(3) = {2.5 * c, -2.5 * s, 0, h};
Point(4) = {6.0 * c, -6.0 * s, 0, h};
Point(5) = {2.5 * c + H * s, -2.5 * s + H * c, 0, h};
Point(6) = {0.5 * c + H * s, -0.5 * s + H * c, 0, h};
Line(1) = {1, 2};   // bed above the layer
Line(2) = {2, 3};   // bed under the layer
Line(3) = {3, 4};   // bed below the layer
Line(4) = {3, 5};   // downstream end (free)
Line(5) = {5, 6};   // free surface
Line(6) = {6, 2};   // upstream end (free)
Curve Loop(1) = {2, 4, 5, 6};
Plane Surface(1) = {1};
Physical Surface("landslide") = {1};
Physical Curve("wall") = {1, 2, 3};
