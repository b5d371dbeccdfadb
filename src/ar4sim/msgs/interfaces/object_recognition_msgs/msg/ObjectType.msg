# Identifies an object type: its key in a database and how to reach that database.

string key
string db
