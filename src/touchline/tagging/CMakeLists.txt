touchline_add_module(NAME tagging MODULES util math geometry track events EXTERNAL SQLite::SQLite3 pugixml::pugixml)
