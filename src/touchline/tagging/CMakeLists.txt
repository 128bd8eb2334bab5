# libpq (Debian libpq-dev) is the PostgreSQL client of the PostgreSQL tag
# store backend (doc/database.md says why libpq and not libpqxx).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET libpq)
touchline_add_module(NAME tagging MODULES util math geometry track events EXTERNAL SQLite::SQLite3 pugixml::pugixml PkgConfig::LIBPQ)
