"""The URDF importer: a URDF file -> a hexgen description (TOML text), in four steps, one module each:

    read (parse and check) -> legs (merge fixed links, find the serial chains and the feet)
    -> mdh (Khalil-Kleinfinger frames and link inertias) -> write (the commented TOML text),

run by ``importer.import_urdf``, which then loads the text with the ordinary TOML loader. ``source`` reads a
description's ``[urdf]`` table (where an imported robot came from) for that loader. This __init__ imports
nothing, so that the loader can use ``source`` while ``importer`` builds on the loader.
"""
