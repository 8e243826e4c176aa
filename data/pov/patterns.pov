// POV-Ray's noise patterns, turbulence and warps, value for value: twelve
// balls (agate, granite, wrinkles, marble and wood with turbulence, dents,
// ripples, waves, a spiral, quilted cushions, spotted under a warp, radial)
// on a floor of bricks, with hexagons on the back wall.
// Reference: povray +W640 +H480 -A +FN File_Gamma=1.0 patterns.pov
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera {
  perspective
  location <0, 7, -11>
  right -x*1.333333
  up y
  angle 46
  look_at <0, 0.2, -0.6>
}
light_source { <-6, 12, -10> color rgb <1, 1, 1> }
background { color rgb <0.1, 0.12, 0.18> }
#declare Plain = finish { ambient 0.2 diffuse 0.8 }
#macro Ball(X, Z, P)
  sphere { <X, 0.9, Z>, 0.85 texture { pigment { P } finish { Plain } } }
#end
#declare P1 = pigment { agate scale 0.6 }
Ball(-3, 1.5, P1)
#declare P2 = pigment { granite scale 1.5 color_map { [0 rgb <0.2, 0.1, 0.1>] [0.5 rgb <0.9, 0.7, 0.6>] [1 rgb 1] } }
Ball(-1, 1.5, P2)
#declare P3 = pigment { wrinkles scale 0.4 color_map { [0 rgb <0.1, 0.2, 0.5>] [1 rgb <1, 0.9, 0.6>] } }
Ball(1, 1.5, P3)
#declare P4 = pigment { marble turbulence 0.8 scale 0.5 color_map { [0 rgb 1] [0.7 rgb <0.5, 0.5, 0.6>] [1 rgb <0.1, 0.1, 0.2>] } }
Ball(3, 1.5, P4)
#declare P5 = pigment { wood turbulence 0.1 octaves 4 scale 0.15 rotate 70*x }
Ball(-3, -0.5, P5)
#declare P6 = pigment { dents scale 0.3 color_map { [0 rgb <1, 0.9, 0.7>] [1 rgb <0.4, 0.1, 0>] } }
Ball(-1, -0.5, P6)
#declare P7 = pigment { ripples frequency 4 translate <1, 0.9, -0.5> color_map { [0 rgb <0, 0.2, 0.5>] [1 rgb <0.7, 0.9, 1>] } }
Ball(1, -0.5, P7)
#declare P8 = pigment { waves frequency 3 scale 0.5 color_map { [0 rgb <0.1, 0.4, 0.2>] [1 rgb <0.9, 1, 0.6>] } }
Ball(3, -0.5, P8)
#declare P9 = pigment { spiral2 4 scale 0.5 translate <-3, 0.9, -2.5> color_map { [0 rgb <1, 0.8, 0>] [1 rgb <0.2, 0, 0.4>] } }
Ball(-3, -2.5, P9)
#declare P10 = pigment { quilted control0 0.3 control1 0.8 scale 0.4 color_map { [0 rgb <0.9, 0.3, 0.3>] [1 rgb 1] } }
Ball(-1, -2.5, P10)
#declare P11 = pigment { spotted warp { turbulence 0.6 octaves 3 } scale 0.3 color_map { [0 rgb 0] [0.5 rgb <0.8, 0.2, 0>] [1 rgb <1, 1, 0.6>] } }
Ball(1, -2.5, P11)
#declare P12 = pigment { radial frequency 6 translate <3, 0, -2.5> }
Ball(3, -2.5, P12)
plane {
  y, 0
  texture { pigment { brick rgb <0.7, 0.7, 0.65>, rgb <0.6, 0.2, 0.1> brick_size <1, 0.4, 0.5> mortar 0.06 } finish { Plain } }
}
plane {
  -z, -4
  texture { pigment { hexagon rgb <0.2, 0.3, 0.5>, rgb <0.8, 0.8, 0.9>, rgb <0.5, 0.1, 0.1> scale 0.6 rotate -90*x } finish { Plain } }
}
