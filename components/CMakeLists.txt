# Thin executables: DDS in, core call, DDS out.
