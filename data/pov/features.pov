// Every construct of the importer's subset, for comparison with POV-Ray.
// Left-handed (POV-Ray's default camera), so the importer mirrors z.
#version 3.7;
global_settings { assumed_gamma 1.0 }
#declare Size = 0.45;
#declare Up = <0, 1, 0>;
camera {
  location <3.2, 4.5, -7.5>
  look_at <0, 0.4, 0>
  angle 52
}
light_source { <-5, 9, -6> color rgb <1, 1, 1> }
light_source { <6, 4, -3> color rgb 0.3 translate -x }
background { color rgb <0.1, 0.12, 0.18> }
#declare Red = texture { pigment { color rgb <0.9, 0.2, 0.15> } finish { ambient 0.1 diffuse 0.8 } }
#declare Blue = pigment { rgb <0.2, 0.35, 0.9> }
#declare Matte = finish { ambient 0.15 diffuse 0.7 }
/* a declared object, used twice */
#declare Post = cylinder { <0, 0, 0>, <0, 1.2, 0>, 0.18 texture { Red } }
plane { y, -1 pigment { color rgb <0.6, 0.6, 0.55> } finish { Matte } }
object { Post translate <-2.2, -1, 1> }
object { Post rotate z*25 translate <2.4, -1, 1.5> }
difference {
  box { <-1, -1, -1>, <1, 1, 1> }
  sphere { 0, 1.3 }
  texture { pigment { Blue } finish { Matte } }
  rotate <10, 35, 0>
  translate <-1.2, 0.2, -0.5>
}
intersection {
  sphere { <0, 0, 0>, 1 }
  sphere { <0, 0, 0>, 0.8 inverse }
  plane { z, 0.3 }
  pigment { rgb <0.95, 0.8, 0.3> }
  scale <1.2, 0.9, 1.2>
  translate <1.5, 0.4, -1>
}
cone { <0, -1, 0>, 0.6, <0, 0.6, 0>, 0 pigment { rgb <0.3, 0.8, 0.4> } translate <0.2, 0, 1.8> }
torus { 0.6, Size/3 rotate x*90 pigment { rgb <0.8, 0.4, 0.9> } translate <-0.3, 1.6, 1.2> }
superellipsoid { <0.3, 0.6> scale Size pigment { rgb <0.9, 0.6, 0.2> } translate <2.6, -0.55, -1.9> }
merge {
  sphere { <0, 0, 0>, 0.3 }
  box { <-0.2, -0.5, -0.2>, <0.2, 0, 0.2> }
  pigment { rgb 0.8 }
  matrix < 1, 0, 0,
           0.3, 1, 0,
           0, 0, 1,
           -2.6, 0.6, -1.4 >
}
blob {
  threshold 0.6
  sphere { <0, 0, 0>, 0.8, 1 pigment { rgb <1, 0.5, 0.5> } }
  sphere { <0.6, 0.3, 0>, 0.7, strength 1 translate y*0.2 }
  cylinder { <-0.6, 0, 0>, <-0.6, 0.9, 0>, 0.4, 1.2 }
  component 0.8, 0.6, <0.2, 0.7, 0.3>
  sturm
  texture { pigment { rgb <0.5, 0.9, 0.9> } }
  translate <0, -0.3, -2.6>
}
