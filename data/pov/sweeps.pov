// Surfaces of revolution and a Bezier patch: a closed sor (a vase, capped
// top and bottom), an open sor (a glass, its inside seen), and a
// bicubic_patch (a saddle) drawn as the surface it is. No floor, so that
// every silhouette is compared.
// Reference: povray +W640 +H480 -A +FN File_Gamma=1.0 sweeps.pov
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera {
  location <0, 4, -9>
  right x*4/3
  up y
  angle 45
  look_at <0, 0.8, 0>
}
light_source { <-6, 10, -8> color rgb <1, 1, 1> }
background { color rgb <0.1, 0.12, 0.18> }
#declare Plain = finish { ambient 0.15 diffuse 0.85 specular 0 phong 0 }

sor { 8,
  <0.0, -0.5>, <0.6, 0.0>, <1.0, 0.5>, <0.9, 1.2>, <0.4, 1.8>, <0.5, 2.2>, <0.7, 2.5>, <0.8, 3.0>
  pigment { color rgb <0.9, 0.5, 0.3> } finish { Plain }
  translate <-2.6, -0.5, 0>
}
sor { 7,
  <0.000000, 0.000000>, <0.118143, 0.000000>, <0.620253, 0.540084>, <0.210970, 0.827004>,
  <0.194093, 0.962025>, <0.286920, 1.000000>, <0.468354, 1.033755>
  open
  pigment { color rgb <0.4, 0.75, 0.45> } finish { Plain }
  scale 2.2
  translate <0, -0.3, 0.5>
}
bicubic_patch { type 1 flatness 0.01 u_steps 4 v_steps 4
  <0, 0, 0>, <1, 1, 0>, <2, 1, 0>, <3, 0, 0>,
  <0, 1, 1>, <1, 0, 1>, <2, 0, 1>, <3, 1, 1>,
  <0, 1, 2>, <1, 0, 2>, <2, 0, 2>, <3, 1, 2>,
  <0, 0, 3>, <1, 1, 3>, <2, 1, 3>, <3, 0, 3>
  pigment { color rgb <0.45, 0.55, 0.95> } finish { Plain }
  translate <-1.5, 0, -1.5>
  rotate <-25, 20, 0>
  scale 0.8
  translate <2.6, 0.7, 0>
}
