isocloud_layer(ir SOURCES
  op.cpp scalar.cpp graph.cpp simplify.cpp tape.cpp interpreter.cpp
  derivative.cpp curvature.cpp printer.cpp sign_form.cpp)
