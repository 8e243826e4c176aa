// POV-Ray's solid noise: a ball eroded by f_noise3d (an isosurface, so
// the noise is traced as a surface) and painted by it through a function
// pigment, and a floor painted by the bozo pattern (the noise itself).
// All must be POV-Ray's noise value for value: its table, its hash and
// its generator 2.
// Reference: povray +W640 +H480 -A +FN File_Gamma=1.0 noise.pov
#version 3.7;
global_settings { assumed_gamma 1.0 }
// What functions.inc declares (kept here so the scene stands alone).
#declare f_noise3d = function { internal(76) }
camera {
  perspective
  location <0, 2.6, -5.5>
  right -x*1.333333  // negative: right-handed coordinates
  up y
  angle 45
  look_at <0, 0.2, 0>
}
light_source { <-5, 9, -7> color rgb <1, 1, 1> }
background { color rgb <0.1, 0.12, 0.18> }
#declare Plain = finish { ambient 0.15 diffuse 0.85 specular 0 phong 0 }

isosurface {
  function { sqrt(x*x + y*y + z*z) - 0.9 - 0.9 * f_noise3d(x * 2.5, y * 2.5, z * 2.5) }
  contained_by { box { <-2, -2, -2>, <2, 2, 2> } }
  threshold 0
  accuracy 0.0005
  max_gradient 12
  texture {
    pigment {
      function { f_noise3d(x * 6, y * 6, z * 6) }
      color_map { [0 color rgb <0.9, 0.55, 0.3>] [1 color rgb <0.3, 0.6, 0.95>] }
    }
    finish { Plain }
  }
}
plane {
  y, -1.2
  texture {
    pigment {
      bozo
      color_map { [0 color rgb <0.1, 0.1, 0.1>] [1 color rgb <0.95, 0.95, 0.9>] }
      scale 0.6
    }
    finish { Plain }
  }
}
