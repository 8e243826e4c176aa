// Interiors: a declared interior with fade_distance, fade_power 2 and a
// fade colour inside a refracting filter glass, and the exponential fade
// (fade_power 1001) inside a transmitting ball of ior 1, over a checker.
// Reference: povray +W320 +H240 -A +FN File_Gamma=1.0 interior.pov
#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 5 }
camera { location <0, 2, -7> look_at <0, 0.8, 0> }
background { rgb <0.4, 0.5, 0.7> }
light_source { <4, 10, -6> rgb 1 }
plane { y, 0 pigment { checker rgb 1 rgb 0.3 } finish { ambient 0.3 diffuse 0.7 } }
#declare I = interior { ior 1.3 fade_distance 0.8 fade_power 2 fade_colour <0.2, 0.6, 1> }
sphere { <-1.3, 1, 0>, 1 pigment { rgbf <1, 1, 1, 0.95> } finish { ambient 0 diffuse 0 phong 0.5 } interior { I } }
sphere { <1.3, 1, 0>, 1 pigment { rgbt <1, 1, 1, 0.9> } finish { ambient 0 diffuse 0 } interior { ior 1.0 fade_distance 1 fade_power 1001 fade_colour <1, 0.5, 0.2> } }
