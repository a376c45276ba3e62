# The engine: one library per concern. Nothing here knows KinectFusion.
