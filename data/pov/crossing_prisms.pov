// Prisms whose sub-prisms cross one another, read by the even-odd rule as
// POV-Ray reads them: two overlapping squares (two L-shapes that touch at
// two corners), prism3a's trapezoid with four crossing squares, and two
// crossing Bezier ovals, swept conically. No floor, so that every
// silhouette is compared.
// Reference: povray +W640 +H480 -A +FN File_Gamma=1.0 crossing_prisms.pov
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera {
  perspective
  location <0, 9, -12>
  right -x*1.333333  // negative: right-handed coordinates
  up y
  angle 45
  look_at <0, 0.3, 0.6>
}
light_source { <-6, 12, -8> color rgb <1, 1, 1> }
background { color rgb <0.1, 0.12, 0.18> }
#declare Plain = finish { ambient 0.1 diffuse 0.9 specular 0 phong 0 }

prism { linear_spline linear_sweep 0, 1, 10,
  <0, 0>, <2, 0>, <2, 2>, <0, 2>, <0, 0>,
  <1, 1>, <3, 1>, <3, 3>, <1, 3>, <1, 1>
  pigment { color rgb <1, 0.55, 0.3> } finish { Plain }
  translate <-5.5, 0, -1>
}

prism { linear_spline linear_sweep 0, 0.6, 25,
  <-1, -1>, <1, -1>, <0.228311, 0.228311>, <-0.228311, 0.228311>, <-1, -1>
  <-0.228311, -0.456621>, <0.228311, -0.456621>, <0.228311, 0>, <-0.228311, 0>, <-0.228311, -0.456621>
  <-0.479452, -0.730594>, <-0.022831, -0.730594>, <-0.022831, -0.273973>, <-0.479452, -0.273973>, <-0.479452, -0.730594>
  <0.027397, -0.730594>, <0.484018, -0.730594>, <0.484018, -0.273973>, <0.027397, -0.273973>, <0.027397, -0.730594>
  <-0.228311, -0.958904>, <0.228311, -0.958904>, <0.228311, -0.502283>, <-0.228311, -0.502283>, <-0.228311, -0.958904>
  pigment { color rgb <0.35, 0.75, 0.45> } finish { Plain }
  scale <2, 1, 2> translate <0, 0, 1>
}

prism { bezier_spline conic_sweep 0.4, 1, 16,
  <-1, 0>, <-1, 0.8>, <1, 0.8>, <1, 0>,  <1, 0>, <1, -0.8>, <-1, -0.8>, <-1, 0>,
  <0, -1.2>, <0.7, -1.2>, <0.7, 1.2>, <0, 1.2>,  <0, 1.2>, <-0.7, 1.2>, <-0.7, -1.2>, <0, -1.2>
  pigment { color rgb <0.4, 0.55, 1> } finish { Plain }
  scale <2.2, 1.6, 2.2> translate <4.5, 0, 0>
}
