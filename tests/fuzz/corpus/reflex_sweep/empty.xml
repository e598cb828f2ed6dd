<reflexes/>
