// Parametric surfaces: a torus and a wavy sheet, each the (u, v)
// rectangle mapped by three functions and cut to its container, drawn as
// a thin shell as POV-Ray draws the surface. No floor, so that every
// silhouette is compared.
// Reference: povray +W640 +H480 -A +FN File_Gamma=1.0 parametric.pov
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera {
  perspective
  location <0, 3, -6>
  right -x*1.333333  // negative: right-handed coordinates
  up y
  angle 45
  look_at <0, 0, 0>
}
light_source { <-6, 12, -8> color rgb <1, 1, 1> }
background { color rgb <0.1, 0.12, 0.18> }
#declare Plain = finish { ambient 0.1 diffuse 0.9 specular 0 phong 0 }

parametric {
  function { (1 + 0.4*cos(v))*cos(u) },
  function { 0.4*sin(v) },
  function { (1 + 0.4*cos(v))*sin(u) }
  <0, 0>, <2*pi, 2*pi>
  contained_by { box { <-1.5, -0.5, -1.5>, <1.5, 0.5, 1.5> } }
  accuracy 0.001
  precompute 18 x, y, z
  pigment { color rgb <1, 0.55, 0.3> } finish { Plain }
  translate <-1.4, 0, 0>
}

parametric {
  function { u },
  function { 0.25*sin(3*u)*cos(2*v) },
  function { v }
  <-1, -1>, <1, 1>
  contained_by { box { <-1, -0.3, -0.8>, <1, 0.3, 0.8> } }
  max_gradient 3
  pigment { color rgb <0.4, 0.55, 1> } finish { Plain }
  rotate -20*x translate <1.4, 0, 0>
}
