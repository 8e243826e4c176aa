// Things scattered on a terrain the way POV-Ray users place them: a
// height field made from a pigment (function height_field), trees dropped
// on it by trace() where a bozo pattern function and the terrain's normal
// allow, a slope-and-altitude texture_map (grass, sand, rock), a wall
// whose bricks come from a repeat warp and pigment_pattern, and a hollow
// sky sphere that casts no shadow.
// Reference: povray +W320 +H240 -A +FN File_Gamma=1.0 scatter.pov
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera {
  location <0, 2.2, -4.2>
  right x*4/3
  look_at <0, 0.3, 0>
  angle 50
}
light_source { <30, 60, -40> color rgb <1.3, 1.25, 1.1> }
sphere {
  0, 100
  pigment { gradient y color_map { [0 rgb <0.6, 0.7, 1>] [0.4 rgb <0.2, 0.3, 0.9>] } scale 100 }
  finish { ambient 1 diffuse 0 }
  hollow
  no_shadow
}
#declare Terrain = height_field {
  function 160, 160 {
    pigment {
      agate
      color_map { [0 rgb 0] [0.4 rgb 0.15] [0.8 rgb 0.7] [1 rgb 1] }
      scale 0.9
    }
  }
  translate <-0.5, 0, -0.5>
  scale <6, 0.9, 6>
}
#declare Grass = texture {
  pigment { rgb <0.3, 0.7, 0.2> }
  normal { granite 0.3 scale 0.2 }
  finish { diffuse 0.7 }
}
#declare Sand = texture { pigment { rgb <0.9, 0.7, 0.4> } finish { specular 0.1 } }
#declare Rock = texture {
  pigment { granite color_map { [0 rgb 0.45] [1 rgb 0.7] } scale 0.5 }
  finish { diffuse 0.6 }
}
object {
  Terrain
  texture {
    slope { y*0.7 altitude y*0.3, 0, 0.9 }
    texture_map { [0.55 Rock] [0.62 Sand] [0.7 Sand] [0.76 Grass] }
  }
}
#declare Seed = seed(7);
#declare Allowed = function { pattern { bozo scale 0.7 } }
#declare Norm = <0, 0, 0>;
#declare I = 0;
#while (I < 120)
  #declare Start = <rand(Seed)*5 - 2.5, 3, rand(Seed)*5 - 2.5>;
  #declare Pos = trace(Terrain, Start, -y, Norm);
  #if (vlength(Norm) > 0 & Norm.y > 0.8 & Allowed(Pos.x, Pos.y, Pos.z) > 0.4)
    union {
      cylinder { 0, y*0.12, 0.015 pigment { rgb <0.4, 0.25, 0.1> } }
      cone { y*0.08, 0.07, y*0.3, 0 pigment { rgb <0.1, 0.4, 0.15> } }
      translate Pos
    }
  #end
  #declare I = I + 1;
#end
box {
  <-1.2, 0, -0.05>, <1.2, 0.5, 0.05>
  pigment {
    pigment_pattern { boxed scale <0.1, 0.04, 1> translate <0.12, 0.05, 0> warp { repeat x*0.24 } warp { repeat y*0.1 } }
    color_map { [0 rgb 0.8] [0.08 rgb 0.8] [0.12 rgb <0.6, 0.2, 0.1>] [1 rgb <0.6, 0.2, 0.1>] }
  }
  translate <0, 0.35, -1.2>
}
