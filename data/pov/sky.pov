// POV-Ray's sky_sphere: a gradient whose pigment map blends a horizon
// colour into turbulent clouds, under a layer of wrinkled haze whose colour
// map lets light through (filter and transmit), seen by a left-handed
// camera over a ball on a checkered floor.
// Reference: povray +W640 +H480 -A +FN File_Gamma=1.0 sky.pov
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera {
  location <0, 1.2, -6>
  right x*1.333333
  up y
  angle 60
  look_at <0, 1.8, 0>
}
light_source { <-6, 12, -10> color rgb <1, 1, 1> }
#declare Clouds = pigment {
  bozo
  turbulence 0.6
  octaves 5
  omega 0.6
  color_map { [0 rgb <0.2, 0.35, 0.8>] [0.6 rgb <0.5, 0.6, 0.9>] [1 rgb 1] }
  scale <0.4, 0.15, 0.4>
}
sky_sphere {
  pigment {
    gradient y
    pigment_map {
      [0.0 rgb <0.9, 0.75, 0.6>]
      [0.15 Clouds]
      [0.6 Clouds scale 0.5 rotate 20*z]
    }
  }
  pigment {
    wrinkles
    color_map {
      [0.0 rgbt <1, 1, 1, 1>]
      [0.5 rgbft <1, 0.8, 0.6, 0.3, 0.5>]
      [1.0 rgbt <1, 1, 1, 0.2>]
    }
    scale 0.3
  }
  rotate 10*y
}
sphere { <0, 1, 0>, 1 texture { pigment { rgb <0.8, 0.3, 0.2> } finish { ambient 0.2 diffuse 0.7 reflection 0.3 } } }
plane {
  y, 0
  texture { pigment { checker rgb <0.7, 0.7, 0.7>, rgb <0.2, 0.25, 0.3> } finish { ambient 0.2 diffuse 0.7 } }
}
