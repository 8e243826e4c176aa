// Transparency as POV-Ray draws it: balls that filter and transmit the
// light behind them, bent by their interior's index (1.5, and 1.33 for a
// hollow look), total internal reflection included, and their shadows
// tinted by what they let through, before a checkered wall.
// Reference: povray +W640 +H480 -A +FN File_Gamma=1.0 glass.pov
#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 8 }
camera {
  perspective
  location <0, 3, -9>
  right -x*1.333333
  up y
  angle 45
  look_at <0, 0.9, 0>
}
light_source { <-5, 10, -8> color rgb <1, 1, 1> }
background { color rgb <0.1, 0.12, 0.18> }
#declare Clear = finish { ambient 0.1 diffuse 0.6 phong 0.8 phong_size 120 reflection 0.1 }
sphere { <-2.4, 1, 0>, 1 texture { pigment { rgbf <0.9, 0.95, 1, 0.9> } finish { Clear } } interior { ior 1.5 } }
sphere { <0, 1, 0>, 1 texture { pigment { rgbt <1, 0.4, 0.3, 0.6> } finish { Clear } } }
sphere { <2.4, 1, 0>, 1 texture { pigment { rgbft <0.3, 1, 0.4, 0.5, 0.3> } finish { Clear } } interior { ior 1.33 } }
box { <-1.2, 0, -2.2>, <1.2, 0.6, -1.6> texture { pigment { bozo color_map { [0 rgbf <1, 1, 0.6, 0.2>] [1 rgbt <0.4, 0.6, 1, 0.8>] } scale 0.3 } finish { Clear } } interior { ior 1.2 } }
plane {
  y, 0
  texture { pigment { checker rgb <0.75, 0.75, 0.7>, rgb <0.25, 0.3, 0.35> } finish { ambient 0.15 diffuse 0.7 } }
}
plane {
  -z, -3
  texture { pigment { checker rgb <0.8, 0.5, 0.3>, rgb <0.2, 0.3, 0.6> scale 0.7 } finish { ambient 0.15 diffuse 0.7 } }
}
