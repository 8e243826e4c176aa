// POV-Ray's fogs: a constant fog that filters (rgbf) and a ground fog
// with a transmit floor, thinning above its offset by its altitude and
// stirred by turbulence, over a checker floor (its colours as `rgb 1 rgb
// 0.2`: two colours), a near ball and a far one.
// Reference: povray +W320 +H240 -A +FN File_Gamma=1.0 fog.pov
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 1, -6> look_at <0, 0.5, 0> }
light_source { <5, 10, -10> rgb 1 }
plane { y, 0 pigment { checker rgb 1 rgb 0.2 } finish { ambient 0.2 diffuse 0.8 } }
sphere { <0, 1, 0>, 1 pigment { rgb <1, 0.3, 0.2> } finish { phong 0.5 } }
sphere { <2.5, 1, 6>, 1 pigment { rgb <0.2, 0.4, 1> } }
fog { distance 12 color rgbf <0.6, 0.7, 0.8, 0.3> }
fog {
  fog_type 2 distance 2 color rgbt <0.9, 0.9, 1, 0.1>
  fog_offset 0.2 fog_alt 0.5
  turbulence <0.5, 0.3, 0.5> turb_depth 0.4 octaves 4
  up <0.1, 1, 0> rotate 10*z
}
