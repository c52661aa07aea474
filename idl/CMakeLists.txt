# Wire types (IDL) for the components; see issue "DDS component service".
