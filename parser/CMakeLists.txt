isocloud_layer(parser
  SOURCES source.cpp lexer.cpp suggest.cpp functions.cpp parser.cpp surface_file.cpp surface.cpp library.cpp
  DEPENDS isocloud::ir)
