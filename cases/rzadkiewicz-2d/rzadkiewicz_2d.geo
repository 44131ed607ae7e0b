// Rzadkiewicz, Mariotti & Heinrich (1997) submarine sand slide (data/experiments/
// rzadkiewicz1997_setup.csv): tank 4.0 m long, still water 1.6 m deep at the toe of a 45 deg
// slope; the sand is a right triangle with its horizontal top 0.1 m below the still water,
// legs 0.65 m, hypotenuse on the slope. x = 0 where the slope meets the still-water level,
// y = 0 the tank floor. Physical groups: surfaces "water", "landslide"; curves "wall".
h = 0.0275;                 // mean element size of the paper (2.75 cm)
Point(1) = {-0.4, 2.0, 0, h};   // slope above the water (walls go to 2.0 m)
Point(2) = {0.0, 1.6, 0, h};    // slope at the still-water level
Point(3) = {0.1, 1.5, 0, h};    // wedge: top-left corner, on the slope
Point(4) = {0.75, 1.5, 0, h};   // wedge: top-right corner
Point(5) = {0.75, 0.85, 0, h};  // wedge: lower corner, on the slope
Point(6) = {1.6, 0.0, 0, h};    // toe of the slope
Point(7) = {4.0, 0.0, 0, h};    // far end of the floor
Point(8) = {4.0, 1.6, 0, h};    // far wall at still-water level
Point(9) = {4.0, 2.0, 0, h};
Line(1) = {1, 2};   // slope above water
Line(2) = {2, 3};   // slope, water side, above the wedge
Line(3) = {3, 5};   // slope under the wedge
Line(4) = {5, 6};   // slope below the wedge
Line(5) = {6, 7};   // floor
Line(6) = {7, 8};   // far wall, wet
Line(7) = {8, 9};   // far wall, dry
Line(8) = {8, 2};   // still-water surface (free)
Line(9) = {3, 4};   // wedge top (sand-water interface)
Line(10) = {4, 5};  // wedge front (sand-water interface)
Curve Loop(1) = {3, -10, -9};
Plane Surface(1) = {1};
Curve Loop(2) = {2, 9, 10, 4, 5, 6, 8};
Plane Surface(2) = {2};
Physical Surface("landslide") = {1};
Physical Surface("water") = {2};
Physical Curve("wall") = {1, 2, 3, 4, 5, 6, 7};
