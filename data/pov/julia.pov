// Julia fractals, POV-Ray's three kinds: a quaternion q^2 + c sliced off
// its k = 0 hyperplane, a quaternion q^3 + c, and a hypercomplex q^2 + c.
// No floor, so that every silhouette is compared.
// Reference: povray +W240 +H180 -A +FN File_Gamma=1.0 julia.pov
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera {
  location <0, 1.5, -6.5>
  right x*4/3
  up y
  angle 50
  look_at <0, 0, 0>
}
light_source { <-5, 8, -6> color rgb <1, 1, 1> }
background { color rgb <0.1, 0.12, 0.18> }
#declare Plain = finish { ambient 0.15 diffuse 0.85 specular 0 phong 0 }

julia_fractal {
  <-0.083, 0.0, -0.83, -0.025>
  quaternion sqr
  max_iteration 7
  precision 200
  slice <0.2, 0, 0.1, 1>, 0.1
  pigment { color rgb <0.9, 0.55, 0.3> } finish { Plain }
  translate <-2.3, 0, 0>
}
julia_fractal {
  <-0.03, 0.5, -0.2, -0.5>
  quaternion cube
  max_iteration 6
  precision 200
  pigment { color rgb <0.4, 0.75, 0.4> } finish { Plain }
  rotate <30, 40, 0>
}
julia_fractal {
  <0.2, 0.1, 0.59, -0.2>
  hypercomplex sqr
  max_iteration 6
  precision 200
  pigment { color rgb <0.45, 0.55, 0.95> } finish { Plain }
  scale 0.8
  rotate <-20, 30, 0>
  translate <2.3, 0, 0>
}
