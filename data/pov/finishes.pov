// POV-Ray's finishes as it computes them: Phong highlights of three
// sizes, a specular one, brilliance, metallic highlights, reflection
// added (and blended under conserve_energy), on a checkered floor.
// Reference: povray +W640 +H480 -A +FN File_Gamma=1.0 finishes.pov
#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 5 }
camera {
  perspective
  location <0, 8, -13>
  right -x*1.333333
  up y
  angle 40
  look_at <0, 0.4, -0.5>
}
light_source { <-6, 12, -10> color rgb <1, 1, 1> }
light_source { <8, 6, -4> color rgb <0.3, 0.3, 0.4> }
background { color rgb <0.1, 0.12, 0.18> }
#macro Ball(X, Z, C, F)
  sphere { <X, 0.9, Z>, 0.85 texture { pigment { rgb C } finish { F } } }
#end
#declare F1 = finish { ambient 0.1 diffuse 0.7 phong 1 phong_size 10 }
#declare F2 = finish { ambient 0.1 diffuse 0.7 phong 0.8 }
#declare F3 = finish { ambient 0.1 diffuse 0.7 phong 0.6 phong_size 300 }
#declare F4 = finish { ambient 0.1 diffuse 0.7 specular 0.7 roughness 0.02 }
#declare F5 = finish { ambient 0.1 diffuse 0.8 brilliance 4 }
#declare F6 = finish { ambient 0.1 diffuse 0.5 brilliance 0.4 phong 0.5 }
#declare F7 = finish { ambient 0.1 diffuse 0.4 phong 1 phong_size 20 metallic }
#declare F8 = finish { ambient 0.1 diffuse 0.4 specular 0.8 roughness 0.05 metallic 0.6 }
#declare F9 = finish { ambient 0.1 diffuse 0.6 reflection 0.4 }
#declare F10 = finish { ambient 0.1 diffuse 0.6 reflection 0.4 conserve_energy }
#declare F11 = finish { ambient 0.05 diffuse 0.3 reflection 0.8 phong 1 phong_size 80 }
#declare F12 = finish { ambient 0.3 diffuse 0.5 phong 0.4 phong_size 5 }
Ball(-3, 1.5, <0.8, 0.2, 0.2>, F1)
Ball(-1, 1.5, <0.2, 0.7, 0.3>, F2)
Ball( 1, 1.5, <0.2, 0.3, 0.8>, F3)
Ball( 3, 1.5, <0.8, 0.7, 0.2>, F4)
Ball(-3, -0.5, <0.7, 0.7, 0.7>, F5)
Ball(-1, -0.5, <0.6, 0.3, 0.7>, F6)
Ball( 1, -0.5, <0.9, 0.6, 0.2>, F7)
Ball( 3, -0.5, <0.7, 0.4, 0.3>, F8)
Ball(-3, -2.5, <0.3, 0.5, 0.8>, F9)
Ball(-1, -2.5, <0.3, 0.5, 0.8>, F10)
Ball( 1, -2.5, <0.2, 0.2, 0.2>, F11)
Ball( 3, -2.5, <0.5, 0.8, 0.5>, F12)
plane {
  y, 0
  texture { pigment { checker rgb <0.75, 0.75, 0.7>, rgb <0.25, 0.3, 0.35> } finish { ambient 0.15 diffuse 0.7 reflection 0.15 } }
}
