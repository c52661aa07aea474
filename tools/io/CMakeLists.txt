# etde_io: recordings (PCL) and configuration (yaml-cpp).
