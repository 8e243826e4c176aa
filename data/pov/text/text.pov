// TrueType text: POV-Ray's Times Roman (timrom.ttf, from povray-includes)
// extruded 0.3 deep, with extra spacing, and a second line of Cyrvetica
// tilted back. Not in data/pov itself, since its fonts come from the
// povray-includes package; tests/pov_agreement.rs skips it without them.
// Reference: povray +W640 +H480 -A +FN File_Gamma=1.0 text.pov
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera {
  location <2.2, 1.5, -5>
  right x*4/3
  up y
  angle 45
  look_at <2.2, 0.4, 0>
}
light_source { <-4, 8, -10> color rgb <1, 1, 1> }
background { color rgb <0.1, 0.12, 0.18> }
#declare Plain = finish { ambient 0.15 diffuse 0.85 specular 0 phong 0 }

text { ttf "timrom.ttf" "Blob&Tree" 0.3, <0.05, 0, 0>
  pigment { color rgb <0.9, 0.55, 0.3> } finish { Plain }
  translate <-0.2, 0.6, 0>
}
#declare Line = text { ttf "cyrvetic" "Quo vadis?" 0.5, 0
  pigment { color rgb <0.4, 0.75, 0.45> } finish { Plain }
}
object { Line
  translate -(min_extent(Line) + max_extent(Line)) / 2
  scale 0.8
  rotate <30, 0, 0>
  translate <2.2, -0.3, 0.5>
}
