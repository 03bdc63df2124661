<?xml version="1.0" encoding="UTF-8"?>
<statistics>
    <vehicles loaded="9" inserted="6" running="2" waiting="3"/>
