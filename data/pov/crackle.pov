// POV-Ray's cell patterns, value for value: crackle as its default form
// (the gap between the two nearest nuclei), with metric 1 and a first-
// distance form, with an offset and turbulence, solid (the noise at the
// nearest nucleus), as a normal, and in a texture map; cells on the floor.
// Reference: povray +W320 +H240 -A +FN File_Gamma=1.0 crackle.pov
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 6, -9> look_at <0, 0.6, 0> angle 50 }
light_source { <-5, 12, -8> rgb 1 }
background { rgb <0.1, 0.12, 0.18> }
#declare Plain = finish { ambient 0.2 diffuse 0.8 }
plane { y, 0 pigment { cells scale 0.7 color_map { [0 rgb <0.2, 0.1, 0.05>] [1 rgb <0.9, 0.8, 0.6>] } } finish { Plain } }
#macro Ball(X, Z, T)
  sphere { <X, 1, Z>, 0.95 texture { T } }
#end
Ball(-2.2, 1.2, texture { pigment { crackle scale 0.4 color_map { [0 rgb 0] [0.05 rgb <0.9, 0.3, 0.1>] [1 rgb <1, 0.9, 0.5>] } } finish { Plain } })
Ball(0, 1.2, texture { pigment { crackle metric 1 form <1, 0, 0> scale 0.5 color_map { [0 rgb <0.1, 0.2, 0.6>] [1 rgb 1] } } finish { Plain } })
Ball(2.2, 1.2, texture { pigment { crackle offset 0.3 turbulence 0.3 scale 0.5 color_map { [0 rgb <0.1, 0.4, 0.1>] [1 rgb <0.9, 1, 0.7>] } } finish { Plain } })
Ball(-2.2, -1.2, texture { pigment { crackle solid scale 0.3 color_map { [0 rgb <0.8, 0.1, 0.1>] [0.5 rgb <0.9, 0.9, 0.2>] [1 rgb <0.1, 0.3, 0.9>] } } finish { Plain } })
Ball(0, -1.2, texture { pigment { rgb <0.8, 0.7, 0.6> } normal { crackle 0.8 scale 0.3 } finish { Plain phong 0.4 } })
Ball(2.2, -1.2, texture { crackle form <0, 1, 0> metric 3 scale 0.4 texture_map { [0.3 pigment { rgb <0.3, 0.1, 0.3> } finish { Plain }] [0.7 pigment { rgb <0.9, 0.8, 1> } finish { Plain phong 0.6 }] } })
