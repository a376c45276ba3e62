# Thin command-line front ends over lib/.
