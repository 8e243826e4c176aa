// Sphere sweeps of the three splines: linear (spheres and the cones
// tangent to each two), b_spline and cubic_spline (cut into pieces), each
// with radii that change along the sweep. No floor, so that every
// silhouette is compared.
// Reference: povray +W640 +H480 -A +FN File_Gamma=1.0 sphere_sweeps.pov
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera {
  perspective
  location <0, 2.5, -9>
  right -x*1.333333  // negative: right-handed coordinates
  up y
  angle 45
  look_at <0, 0.6, 0>
}
light_source { <-6, 12, -8> color rgb <1, 1, 1> }
background { color rgb <0.1, 0.12, 0.18> }
#declare Plain = finish { ambient 0.1 diffuse 0.9 specular 0 phong 0 }

sphere_sweep { linear_spline 4,
  <-0.6, 0, 0>, 0.35, <0.2, 1.2, 0.3>, 0.15, <0.7, 0.3, -0.2>, 0.25, <0.9, 1.6, 0>, 0.1
  pigment { color rgb <1, 0.55, 0.3> } finish { Plain }
  translate <2.2, 0, 0>
}

sphere_sweep { b_spline 6,
  < 0.50, 1.00, 0>, 0.35, <-0.50, 1.00, 0>, 0.25, <-0.50, 0.00, 0>, 0.15,
  < 0.50, 0.00, 0>, 0.25, < 0.50, 1.00, 0>, 0.15, <-0.50, 1.00, 0>, 0.10
  tolerance 0.1
  pigment { color rgb <0.35, 0.75, 0.45> } finish { Plain }
  scale 1.4 translate <0, 0.2, 0>
}

sphere_sweep { cubic_spline 6,
  <-1.0, 0.0, 0>, 0.1, <-0.6, 0.2, 0.2>, 0.2, <-0.2, 1.4, -0.2>, 0.3,
  < 0.3, 0.4, 0.3>, 0.2, < 0.6, 1.6, 0>, 0.1, <1.0, 2.0, 0>, 0.2
  pigment { color rgb <0.4, 0.55, 1> } finish { Plain }
  translate <-2.4, 0, 0>
}
