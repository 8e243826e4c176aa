// The values of POV-Ray 3.7's noise, turbulence and patterns at 12 points,
// printed to the debug stream: data/reference/pattern_values.txt holds
// them. Remake it with
//   povray -D +W1 +H1 +Ipattern_values.pov 2>&1 \
//     | grep -E "^[a-z_0-9.]+ [0-9]+ -?[0-9]" > pattern_values.txt
// Each line is: what, the point's index in Pts, the value (vturbulence's
// components as .x, .y, .z).
#version 3.7;
global_settings { assumed_gamma 1 }
#declare Pts = array[12] {
 <0.3,0.7,0.2>, <-1.25,0.5,2.75>, <3.1,-2.2,0.45>, <-0.6,-0.35,-1.8>,
 <10.2,4.4,-7.7>, <0.05,1.95,0.5>, <-3.3,2.2,1.1>, <1.5,1.5,-1.5>,
 <0.77,-0.123,5.5>, <-7.1,-0.9,0.3>, <2.25,0.0,-0.75>, <0.001,0.002,0.003> }
#macro Show(Name, F)
 #local I = 0;
 #while (I < 12)
  #local P = Pts[I];
  #debug concat(Name, " ", str(I,0,0), " ", str(F(P.x,P.y,P.z),0,15), "\n")
  #local I = I + 1;
 #end
#end
#macro VShow(Name, Oct)
 #local I = 0;
 #while (I < 12)
  #local P = Pts[I];
  #local V = vturbulence(2, 0.5, Oct, P);
  #debug concat(Name, ".x ", str(I,0,0), " ", str(V.x,0,15), "\n")
  #debug concat(Name, ".y ", str(I,0,0), " ", str(V.y,0,15), "\n")
  #debug concat(Name, ".z ", str(I,0,0), " ", str(V.z,0,15), "\n")
  #local I = I + 1;
 #end
#end
VShow("dnoise", 1)
VShow("dturb3", 3)
Show("noise", function { pattern { bozo } })
Show("noise1", function { pattern { bozo noise_generator 1 } })
Show("noise3", function { pattern { bozo noise_generator 3 } })
Show("agate", function { pattern { agate } })
Show("agate_t", function { pattern { agate agate_turb 0.7 turbulence 0.5 octaves 3 lambda 2.5 omega 0.6 } })
Show("agate1", function { pattern { agate noise_generator 1 } })
Show("agate3", function { pattern { agate noise_generator 3 } })
Show("dents", function { pattern { dents } })
Show("granite", function { pattern { granite } })
Show("granite1", function { pattern { granite noise_generator 1 } })
Show("wrinkles", function { pattern { wrinkles } })
Show("wrinkles1", function { pattern { wrinkles noise_generator 1 } })
Show("marble", function { pattern { marble } })
Show("marble_t", function { pattern { marble turbulence 0.5 } })
Show("marble_t1", function { pattern { marble turbulence 0.8 noise_generator 1 } })
Show("wood", function { pattern { wood } })
Show("wood_t", function { pattern { wood turbulence 0.3 } })
Show("wood_tv", function { pattern { wood turbulence <0.3,0.1,0.2> octaves 4 } })
Show("bozo_t", function { pattern { bozo turbulence 0.4 } })
Show("bozo_ts", function { pattern { bozo turbulence 0.4 scale 0.5 } })
Show("bozo_st", function { pattern { bozo scale 0.5 turbulence 0.4 } })
Show("leopard", function { pattern { leopard } })
Show("onion", function { pattern { onion } })
Show("radial", function { pattern { radial } })
Show("ripples", function { pattern { ripples } })
Show("ripples_f", function { pattern { ripples frequency 3 phase 0.2 } })
Show("waves", function { pattern { waves } })
Show("waves_f", function { pattern { waves frequency 2 phase 0.1 } })
Show("spiral1", function { pattern { spiral1 3 } })
Show("spiral2", function { pattern { spiral2 5 } })
Show("spiral1_t", function { pattern { spiral1 2 turbulence 0.3 } })
Show("quilted", function { pattern { quilted } })
Show("quilted_c", function { pattern { quilted control0 0.2 control1 0.9 } })
Show("hexagon", function { pattern { hexagon } })
Show("brick", function { pattern { brick } })
Show("brick_s", function { pattern { brick brick_size <1,0.4,0.6> mortar 0.1 } })
Show("checker", function { pattern { checker } })
Show("gradient", function { pattern { gradient <1,2,0> } })
Show("cylindrical", function { pattern { cylindrical } })
Show("spherical", function { pattern { spherical } })
Show("boxed", function { pattern { boxed } })
Show("planar", function { pattern { planar } })
Show("cells", function { pattern { cells } })
Show("crackle", function { pattern { crackle } })
Show("marble_sine", function { pattern { marble sine_wave } })
Show("bozo_w", function { pattern { bozo warp { turbulence 0.5 } scale 0.5 } })
Show("bozo_sw", function { pattern { bozo scale 0.7 warp { turbulence <0.2,0.5,0.1> octaves 3 lambda 3 } rotate 30*y } })
Show("marble_tw", function { pattern { marble turbulence 0.5 warp { turbulence 0.3 omega 0.7 } translate <0.3,0,0> } })
Show("granite_tri", function { pattern { granite triangle_wave frequency 2 } })
