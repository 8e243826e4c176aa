// POV-Ray's normals: twelve balls whose shading normal is tilted by a
// pattern (bumps, dents, wrinkles, ripples, waves and quilted by their own
// rules; granite, marble with turbulence, agate through a slope map,
// leopard, spotted and wood by their slopes), on a rippled floor.
// Reference: povray +W640 +H480 -A +FN File_Gamma=1.0 normals.pov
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
#macro Ball(X, Z, N)
  sphere { <X, 0.9, Z>, 0.85 texture { pigment { rgb <0.9, 0.8, 0.7> } normal { N } finish { Plain } } }
#end
#declare N1 = normal { bumps 0.6 scale 0.2 }
#declare N2 = normal { dents 2 scale 0.3 }
#declare N3 = normal { wrinkles 0.8 scale 0.4 }
#declare N4 = normal { ripples 0.7 frequency 3 translate <3, 0.9, 1.5> }
#declare N5 = normal { waves 0.6 frequency 2 scale 0.5 }
#declare N6 = normal { quilted 0.8 control0 0.2 control1 0.9 scale 0.3 }
#declare N7 = normal { granite 0.4 scale 1.5 }
#declare N8 = normal { marble 0.8 turbulence 0.6 scale 0.5 }
#declare N9 = normal { agate 0.5 slope_map { [0 <0, 1>] [0.5 <1, 0>] [1 <0, -1>] } scale 0.8 }
#declare N10 = normal { leopard 1.5 scale 0.1 }
#declare N11 = normal { spotted 1 accuracy 0.05 scale 0.3 }
#declare N12 = normal { wood 0.6 scale 0.2 rotate 60*x }
Ball(-3, 1.5, N1)
Ball(-1, 1.5, N2)
Ball( 1, 1.5, N3)
Ball( 3, 1.5, N4)
Ball(-3, -0.5, N5)
Ball(-1, -0.5, N6)
Ball( 1, -0.5, N7)
Ball( 3, -0.5, N8)
Ball(-3, -2.5, N9)
Ball(-1, -2.5, N10)
Ball( 1, -2.5, N11)
Ball( 3, -2.5, N12)
plane {
  y, 0
  texture { pigment { rgb <0.5, 0.55, 0.6> } normal { ripples 0.4 frequency 5 } finish { Plain } }
}
