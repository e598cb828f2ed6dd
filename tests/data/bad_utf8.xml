<?xml version="1.0"?>
<!-- Latin-1 bytes in a UTF-8 file -->
<muscle name="café" mass="0.15"/>
