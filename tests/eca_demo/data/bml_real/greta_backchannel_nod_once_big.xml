<?xml version="1.0" encoding="ISO-8859-1" ?>
<fml-apml>

	<bml>
            
            <head id="Nod_Big" start="0.0" end="0.5" lexeme="NOD" />
            
	</bml>

	<fml>
	</fml>

</fml-apml>
